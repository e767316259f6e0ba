#!/usr/bin/env python3
"""Forged uplink datagrams for the attack tests (not a test itself).

  uplink_forge.py flood HOST:PORT RATE SECONDS   well-formed 2 KB start frames claiming
                                                 station 1 with a random MAC, RATE a second
  uplink_forge.py replay HOST:PORT FILE          every datagram captured in FILE (one hex line
                                                 each, as `capture` writes), sent once
  uplink_forge.py capture LISTEN FORWARD FILE SECONDS
                                                 a UDP relay between a station and a remote:
                                                 datagrams from the station to LISTEN go on to
                                                 FORWARD and are written to FILE as hex
"""
import os
import socket
import struct
import sys
import time


def addr(text):
    host, port = text.rsplit(":", 1)
    return host, int(port)


def forged_start(packet):
    n = 1909  # a PrimitiveCommand (docs/uplink.md)
    # magic, version 2, start, station 1 -> remote, length, packet, seq, ack, sack, epoch
    head = struct.pack("<BBBBBBHQIIIQ", 0x47, 0x55, 2, 1, 1, 0, n, packet, 1, 0, 0, 0)
    return head + os.urandom(n) + os.urandom(32)


def flood(target, rate, seconds):
    s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    t0 = time.monotonic()
    k = 0
    while True:
        due = t0 + k / rate
        now = time.monotonic()
        if now - t0 >= seconds:
            break
        if due > now:
            time.sleep(due - now)
        s.sendto(forged_start(k + 1), target)
        k += 1
    print(f"sent {k} forged datagrams")


def replay(target, path):
    s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    k = 0
    with open(path) as f:
        for line in f:
            if line.strip():
                s.sendto(bytes.fromhex(line.strip()), target)
                k += 1
                time.sleep(0.002)
    print(f"replayed {k} datagrams")


def capture(listen, forward, path, seconds):
    s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    s.bind(listen)
    s.settimeout(0.05)
    up = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    up.settimeout(0.0)
    station = None
    t0 = time.monotonic()
    with open(path, "w") as f:
        while time.monotonic() - t0 < seconds:
            try:
                d, a = s.recvfrom(4096)
                station = a
                f.write(d.hex() + "\n")
                f.flush()
                up.sendto(d, forward)
            except socket.timeout:
                pass
            while True:
                try:
                    d, _ = up.recvfrom(4096)
                except (BlockingIOError, socket.timeout):
                    break
                if station:
                    s.sendto(d, station)


def main():
    cmd = sys.argv[1]
    if cmd == "flood":
        flood(addr(sys.argv[2]), float(sys.argv[3]), float(sys.argv[4]))
    elif cmd == "replay":
        replay(addr(sys.argv[2]), sys.argv[3])
    elif cmd == "capture":
        capture(addr(sys.argv[2]), addr(sys.argv[3]), sys.argv[4], float(sys.argv[5]))
    else:
        sys.exit(__doc__)


if __name__ == "__main__":
    main()
