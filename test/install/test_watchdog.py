#!/usr/bin/env python3
"""Watchdog test: a small service manager speaking systemd's notify protocol
(an AF_UNIX datagram socket named by NOTIFY_SOCKET, WATCHDOG_USEC) supervises
real daemons the way a Type=notify unit with WatchdogSec does:

1. the daemon sends READY=1 once initialised;
2. it sends WATCHDOG=1 at least every half interval while its loop runs;
3. a stuck loop (SIGSTOP) sends nothing; the manager sees the watchdog
   expire, kills the daemon (SIGABRT, then SIGKILL, as systemd does) and
   starts it again, and the new process is READY and kicking again;
4. SIGINT ends it cleanly with STOPPING=1 and exit status 0.

usage: test_watchdog.py BIN_DIR   (cp-obu and cp-chemu, over memq://)
"""
import os
import signal
import socket
import subprocess
import sys
import tempfile
import time

WATCHDOG_S = 0.6
FAILS = []


def check(cond, what):
    print(("ok   " if cond else "FAIL ") + what)
    if not cond:
        FAILS.append(what)


class Manager:
    def __init__(self, tmp):
        self.path = os.path.join(tmp, "notify")
        self.sock = socket.socket(socket.AF_UNIX, socket.SOCK_DGRAM)
        self.sock.bind(self.path)
        self.sock.settimeout(0.05)

    def start(self, argv):
        env = dict(os.environ, NOTIFY_SOCKET=self.path,
                   WATCHDOG_USEC=str(int(WATCHDOG_S * 1e6)))
        env.pop("WATCHDOG_PID", None)
        self.proc = subprocess.Popen(argv, env=env, stdout=subprocess.DEVNULL,
                                     stderr=subprocess.PIPE, text=True)
        self.last_kick = None
        self.kicks = 0
        self.ready_at = None
        self.stopping = False
        self.t0 = time.monotonic()

    def pump(self, seconds):
        """Reads notifications for `seconds`; returns the watchdog expiry
        time if the daemon missed its interval, else None."""
        end = time.monotonic() + seconds
        while time.monotonic() < end:
            try:
                msg = self.sock.recv(4096).decode(errors="replace")
            except socket.timeout:
                msg = ""
            now = time.monotonic()
            for line in msg.splitlines():
                if line == "READY=1" and self.ready_at is None:
                    self.ready_at = now
                    self.last_kick = now
                elif line == "WATCHDOG=1":
                    self.kicks += 1
                    self.last_kick = now
                elif line == "STOPPING=1":
                    self.stopping = True
            if self.last_kick is not None and now - self.last_kick > WATCHDOG_S:
                return now
        return None

    def kill(self):
        # systemd's WatchdogSignal default is SIGABRT; a stopped process
        # only acts on it once continued, so SIGKILL follows.
        self.proc.send_signal(signal.SIGABRT)
        self.proc.send_signal(signal.SIGCONT)
        try:
            self.proc.wait(timeout=2)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            self.proc.wait()


def supervise(name, argv, tmp):
    m = Manager(os.path.join(tmp))
    m.start(argv)
    expired = m.pump(3.0)
    check(m.ready_at is not None, f"{name}: READY=1 ({(m.ready_at or 0) - m.t0:.3f} s after start)")
    check(expired is None, f"{name}: no watchdog expiry while running")
    rate = m.kicks / 3.0
    check(m.kicks >= int(3.0 / (WATCHDOG_S / 2)) - 2,
          f"{name}: {m.kicks} WATCHDOG=1 in 3 s ({rate:.1f}/s, interval {WATCHDOG_S} s)")

    # A stuck loop: the daemon stops kicking, the manager restarts it.
    m.proc.send_signal(signal.SIGSTOP)
    stopped = time.monotonic()
    expired = m.pump(3.0)
    check(expired is not None and expired - stopped <= WATCHDOG_S + 0.2,
          f"{name}: stuck loop detected by the watchdog after "
          f"{(expired - stopped) if expired else float('nan'):.3f} s")
    m.kill()
    check(m.proc.returncode != 0, f"{name}: stuck process killed (status {m.proc.returncode})")
    m.sock.close()
    os.unlink(m.path)

    m = Manager(tmp)
    m.start(argv)
    expired = m.pump(2.0)
    check(m.ready_at is not None and expired is None and m.kicks >= 2,
          f"{name}: restarted process READY and kicking ({m.kicks} kicks in 2 s)")
    m.proc.send_signal(signal.SIGINT)
    try:
        rc = m.proc.wait(timeout=5)
    except subprocess.TimeoutExpired:
        m.proc.kill()
        rc = "timeout"
    m.pump(0.2)
    check(rc == 0 and m.stopping, f"{name}: SIGINT -> STOPPING=1, exit {rc}")
    m.sock.close()
    os.unlink(m.path)


def main():
    bindir = sys.argv[1]
    with tempfile.TemporaryDirectory() as tmp:
        supervise("cp-obu", [os.path.join(bindir, "cp-obu"), "--id", "7", "--role", "helper",
                             "--lcm-url", "memq://"], tmp)
        supervise("cp-chemu", [os.path.join(bindir, "cp-chemu"), "--lcm-url", "memq://"], tmp)
    if FAILS:
        print(f"test_watchdog: {len(FAILS)} failure(s)")
        return 1
    print("test_watchdog: all checks passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
