#!/usr/bin/env python3
"""Example client of `dome sim --tcp PORT` (SPEC §10, USARSim style); stdlib only.

Drives forward with DRIVE, then uses the five-command controller with CMD,
prints the SEN/STA/TOUCH/ERR lines it receives, and sends one malformed line
to show that the server answers ERR and keeps the connection.

    build/bin/dome sim --world hall --tcp 5555 --duration 20 &
    python3 apps/scripts/usarsim_client.py --port 5555
"""
import argparse
import socket
import time


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--host", default="127.0.0.1")
    ap.add_argument("--port", type=int, required=True)
    ap.add_argument("--seconds", type=float, default=6.0, help="how long to drive")
    args = ap.parse_args()

    for _ in range(50):  # the server may still be starting
        try:
            sock = socket.create_connection((args.host, args.port), timeout=1.0)
            break
        except OSError:
            time.sleep(0.1)
    else:
        raise SystemExit(f"cannot connect to {args.host}:{args.port}")
    sock.settimeout(0.05)
    f = sock.makefile("rwb", buffering=0)

    def send(line):
        sock.sendall((line + "\n").encode())

    plan = [
        (0.0, "DRIVE {Left 0.5} {Right 0.5}"),   # half speed ahead (normalised wheel speeds)
        (1.0, "DRIVE {Left 0.5} {Right 0.3}"),   # gentle right
        (2.0, "CMD {Name STOP}"),
        (2.5, "CMD {Name FORWARD}"),             # the Mealy machine: (25, 25)
        (3.0, "CMD {Name FORWARD}"),             # (50, 50)
        (3.5, "CMD {Name RIGHT}"),               # (60, 40), state q2
        (4.0, "THIS IS NOT A COMMAND"),          # answered with ERR, connection kept
        (5.0, "CMD {Name STOP}"),
    ]
    start = time.monotonic()
    counts = {}
    buf = b""
    while time.monotonic() - start < args.seconds:
        now = time.monotonic() - start
        while plan and plan[0][0] <= now:
            send(plan.pop(0)[1])
        try:
            data = sock.recv(65536)
            if not data:
                print("server closed the connection")
                break
            buf += data
        except socket.timeout:
            continue
        while b"\n" in buf:
            line, buf = buf.split(b"\n", 1)
            text = line.decode(errors="replace")
            kind = text.split(" ", 1)[0]
            counts[kind] = counts.get(kind, 0) + 1
            if kind in ("STA", "TOUCH", "ERR") or counts[kind] % 10 == 1:
                print(text)
    sock.close()
    print("received:", ", ".join(f"{k} {v}" for k, v in sorted(counts.items())))


if __name__ == "__main__":
    main()
