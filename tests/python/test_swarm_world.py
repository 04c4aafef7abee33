"""The free-running world's side of an authenticated team, without processes: what it accepts on TX channels."""
from types import SimpleNamespace as NS

from dexplore.auth import TeamKey, seal
from dexplore.msgs import pose_t
from dexplore.swarm.world import Buses, FreeRunningHub


class _Lcm:
    def subscribe(self, channel, handler):
        pass


def _hub(keys):
    return FreeRunningHub(Buses(_Lcm(), _Lcm()), 2, NS(width=8, height=8, resolution=0.5, origin=(0.0, 0.0)),
                          keys=keys)


def _beacon(robot):
    p = pose_t()
    p.utime, p.robot_id, p.x, p.y = 10, robot, 1.0, 1.0
    return p.encode()


def test_an_authenticated_team_s_world_forwards_only_tx_messages_its_key_sealed():
    key = TeamKey(7, bytes(range(32)))
    hub = _hub([key])
    hub._on_tx("DX0_TX_BEACON", seal(key, 0, "BEACON", 1, 10, _beacon(0)))
    assert len(hub.robots[0].tx) == 1 and hub.radio.unauthentic == 0
    forged = [
        _beacon(0),                                                          # not sealed
        seal(TeamKey(7, b"\x01" * 32), 0, "BEACON", 2, 10, _beacon(0)),      # a guessed key under the team's id
        seal(TeamKey(8, bytes(range(32))), 0, "BEACON", 3, 10, _beacon(0)),  # an unknown key id
        seal(key, 1, "BEACON", 4, 10, _beacon(1)),                           # robot 1's seal on robot 0's channel
        seal(key, 0, "PLAN", 5, 10, _beacon(0)),                             # sealed as another kind
    ]
    tampered = bytearray(seal(key, 0, "BEACON", 6, 10, _beacon(0)))
    tampered[50] ^= 1                                                        # a payload bit flipped after sealing
    for data in forged + [bytes(tampered)]:
        hub._on_tx("DX0_TX_BEACON", data)
    assert len(hub.robots[0].tx) == 1 and hub.radio.unauthentic == 6


def test_without_authentication_the_world_forwards_tx_messages_as_they_are():
    hub = _hub(None)
    hub._on_tx("DX1_TX_BEACON", _beacon(1))
    assert len(hub.robots[1].tx) == 1 and hub.radio.unauthentic == 0
