"""A python-can bus on the seactl CAN hub: an AF_UNIX SOCK_SEQPACKET socket carrying one
`struct can_frame` of <linux/can.h> per packet (can_id u32, len u8, 3 pad bytes, data[8]),
exactly what `seactl canhub PATH` relays and the seactl unix: transport writes."""
import select
import socket
import struct
import time

import can

CAN_EFF_FLAG = 0x80000000
CAN_RTR_FLAG = 0x40000000
CAN_ERR_FLAG = 0x20000000
CAN_SFF_MASK = 0x000007FF
CAN_EFF_MASK = 0x1FFFFFFF
FRAME = struct.Struct("=IB3x8s")  # struct can_frame, 16 bytes


class UnixHubBus(can.BusABC):
    """python-can bus whose channel is the hub's socket path."""

    def __init__(self, channel, **kwargs):
        self._sock = socket.socket(socket.AF_UNIX, socket.SOCK_SEQPACKET)
        self._sock.connect(channel)
        self.channel_info = f"seactl canhub unix:{channel}"
        super().__init__(channel=channel, **kwargs)

    def send(self, msg, timeout=None):
        can_id = msg.arbitration_id
        if msg.is_extended_id:
            can_id |= CAN_EFF_FLAG
        if msg.is_remote_frame:
            can_id |= CAN_RTR_FLAG
        if msg.is_error_frame:
            can_id |= CAN_ERR_FLAG
        data = bytes(msg.data)
        self._sock.send(FRAME.pack(can_id, len(data), data.ljust(8, b"\0")))

    def _recv_internal(self, timeout):
        ready, _, _ = select.select([self._sock], [], [], timeout)
        if not ready:
            return None, False
        packet = self._sock.recv(64)
        if not packet:
            raise can.CanOperationError("the seactl hub closed the connection")
        if len(packet) != FRAME.size:
            return None, False
        can_id, length, data = FRAME.unpack(packet)
        extended = bool(can_id & CAN_EFF_FLAG)
        msg = can.Message(
            timestamp=time.time(),
            arbitration_id=can_id & (CAN_EFF_MASK if extended else CAN_SFF_MASK),
            is_extended_id=extended,
            is_remote_frame=bool(can_id & CAN_RTR_FLAG),
            is_error_frame=bool(can_id & CAN_ERR_FLAG),
            dlc=min(length, 8),
            data=data[: min(length, 8)],
        )
        return msg, False

    def shutdown(self):
        super().shutdown()
        self._sock.close()


def connect_network(path):
    """A canopen.Network on the hub at `path`, with its notifier running."""
    import canopen

    bus = UnixHubBus(path)
    network = canopen.Network(bus)
    network.notifier = can.Notifier(bus, network.listeners, 0.5)
    return network
