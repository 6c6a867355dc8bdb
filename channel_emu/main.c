/* cp-chemu: the sidelink channel emulator. Thin main: --simulate runs the
 * offline highway (offline.c); anything else runs the live daemon (emu.c via
 * emu_main.c). */
#include <string.h>

#include "offline.h"

int sl_daemon_main(int argc, char **argv);

int main(int argc, char **argv)
{
    for (int i = 1; i < argc; i++)
        if (strcmp(argv[i], "--simulate") == 0)
            return sl_offline_main(argc, argv);
    return sl_daemon_main(argc, argv);
}
