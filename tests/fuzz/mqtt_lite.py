"""Just enough MQTT 3.1.1 (standard library only) for the harness to play a hostile peer:
connect, publish any bytes on any topic, subscribe and read what comes. Not a client for
anything else: no reconnects, no QoS 2, one packet at a time.

Every PUBLISH the broker sends is acknowledged and kept, also one that comes while we wait for
another answer (a SUBACK, a PUBACK): a persistent session gets its queued messages right after
CONNACK, and an unacknowledged QoS 1 message holds one of the broker's in-flight slots
(mosquitto's max_inflight_messages, 20) until the next connection; with them all held the
broker sends nothing more, and the subscription looks dead.
"""
import collections
import socket
import struct
import time


def _length(n):
    out = bytearray()
    while True:
        byte, n = n % 128, n // 128
        out.append(byte | (0x80 if n else 0))
        if not n:
            return bytes(out)


def _string(b):
    return struct.pack("!H", len(b)) + b


class Client:
    def __init__(self, port, client_id, host="127.0.0.1", timeout=5.0, username=None, password=None,
                 clean=True):
        self.sock = socket.create_connection((host, port), timeout=timeout)
        self.next_id = 1
        self.pending = collections.deque()  # (topic, payload) read while waiting for an answer
        flags = 0x02 if clean else 0x00
        payload = _string(client_id.encode())
        if username is not None:
            flags |= 0x80
            payload += _string(username.encode())
            if password is not None:
                flags |= 0x40
                payload += _string(password.encode())
        variable = _string(b"MQTT") + bytes([4, flags]) + struct.pack("!H", 30)
        self._send(0x10, variable + payload)
        kind, body, _ = self.read()
        if kind != 0x20 or len(body) != 2 or body[1] != 0:
            raise ConnectionError(f"broker refused the connection: {body!r}")

    def _send(self, first, body):
        self.sock.sendall(bytes([first]) + _length(len(body)) + body)

    def _exact(self, n):
        data = b""
        while len(data) < n:
            chunk = self.sock.recv(n - len(data))
            if not chunk:
                raise ConnectionError("the broker closed the connection")
            data += chunk
        return data

    def read(self):
        """The next packet: (type, body, first byte with its flags)."""
        first = self._exact(1)[0]
        n, shift = 0, 0
        while True:
            byte = self._exact(1)[0]
            n |= (byte & 0x7F) << shift
            shift += 7
            if not byte & 0x80:
                break
        return first & 0xF0, self._exact(n), first

    def _take_publish(self, first, body):
        """A PUBLISH packet: acknowledged if QoS 1; (topic, payload)."""
        tlen = struct.unpack("!H", body[:2])[0]
        topic = body[2:2 + tlen].decode("utf-8", "replace")
        rest = body[2 + tlen:]
        if first & 0x06:  # QoS 1: a packet id, then our acknowledgement
            pid, rest = rest[:2], rest[2:]
            self._send(0x40, pid)
        return topic, rest

    def _answer(self, kind_wanted, pid=None):
        """Reads until a packet of `kind_wanted` (with packet id `pid` if given); messages that
        come first are acknowledged and kept for messages()."""
        while True:
            kind, body, first = self.read()
            if kind == 0x30:
                self.pending.append(self._take_publish(first, body))
            elif kind == kind_wanted and (pid is None or struct.unpack("!H", body[:2])[0] == pid):
                return body

    def publish(self, topic, payload, retain=False):
        """QoS 1: returns once the broker has acknowledged it."""
        pid = self.next_id
        self.next_id = self.next_id % 65535 + 1
        self._send(0x32 | (1 if retain else 0),
                   _string(topic.encode("utf-8", "surrogateescape")) + struct.pack("!H", pid) + payload)
        self._answer(0x40, pid)

    def subscribe(self, topic):
        pid = self.next_id
        self.next_id = self.next_id % 65535 + 1
        self._send(0x82, struct.pack("!H", pid) + _string(topic.encode()) + b"\x01")
        return self._answer(0x90, pid)[2:]

    def messages(self, seconds, stop=None):
        """(topic, payload) of PUBLISH packets received within `seconds` (or until `stop()`
        says so; it is asked at least every half second). Keeps the connection alive."""
        deadline = time.monotonic() + seconds
        last_ping = time.monotonic()
        while self.pending:
            yield self.pending.popleft()
        while time.monotonic() < deadline and not (stop and stop()):
            if time.monotonic() - last_ping > 10:
                self._send(0xC0, b"")  # PINGREQ: the keepalive is 30 s
                last_ping = time.monotonic()
            self.sock.settimeout(max(0.01, min(0.5, deadline - time.monotonic())))
            try:
                first = self._exact(1)[0]
            except (socket.timeout, TimeoutError):
                continue
            self.sock.settimeout(5)  # the rest of the packet follows
            n, shift = 0, 0
            while True:
                byte = self._exact(1)[0]
                n |= (byte & 0x7F) << shift
                shift += 7
                if not byte & 0x80:
                    break
            body = self._exact(n)
            if first & 0xF0 != 0x30:
                continue
            yield self._take_publish(first, body)

    def close(self):
        try:
            self._send(0xE0, b"")
            self.sock.close()
        except OSError:
            pass
