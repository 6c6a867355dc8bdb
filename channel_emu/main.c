/* cp-chemu: the sidelink channel emulator, the live daemon (emu.c via
 * emu_main.c). The offline highway is cp-slsim (slsim_main.c). */
int sl_daemon_main(int argc, char **argv);

int main(int argc, char **argv)
{
    return sl_daemon_main(argc, argv);
}
