"""Relay policies for multi-hop plan gossip (docs/design.md section 2, MH).

At every publish (2 Hz by default) each robot that has radio neighbours asks
the episode's relay policy what to broadcast: its own plan and/or some of the
plans it stores (the newest plan of every other source it knows, fresh ones
only under the PPI/MH storage rule). Forwarded copies keep the source id and
generation time; the hop count grows by one per relay.

Built-ins (C++): ``one-hop`` (own plan only; dmce, dmce+ppi), ``flood-latest``
(own + every stored plan; the paper's MH),
``hop-limited`` (plans that have made fewer than k relays), ``byte-budget``
(a token bucket of bytes per second per robot) and ``adaptive-gossip`` (each
stored plan with probability min(1, relayers / neighbours), a deterministic
hash draw: dense clusters relay each plan about ``relayers`` times per
neighbourhood, sparse chains flood; the default of the +mh methods, with
``gossip.relayers = 12``, which is flood-latest wherever no robot hears more
than 12 others). Write your own in Python::

    from dexplore import relay

    class NearestFirst(relay.RelayPolicy):
        '''Forward at most two stored plans: the freshest ones.'''

        def name(self):
            return "freshest-two"

        def select(self, ctx):
            order = sorted(range(len(ctx.stored)), key=lambda i: -ctx.stored[i].generation_time_s)
            return order[:2]            # or relay.RelayChoice(send_own=True, relay=order[:2])

    dexplore.run_episode(dexplore.EpisodeConfig(method="dmce+mh", relay_policy=NearestFirst()))

A plain function ``f(ctx) -> indices`` works too (wrapped by :class:`FunctionRelay`).
``select`` runs inside the simulation loop, once per publish and robot, in
robot order, so a stateful policy is deterministic. ``ctx`` is a
:class:`RelayContext` (``robot_id``, ``time_s``, ``publish_period_s``,
``has_own_plan``, ``own_plan``, ``stored``, ``neighbors``); plans are
:class:`PeerPlan` (``source_id``, ``sender_id``, ``hop_count``, ``sequence``,
``generation_time_s``, ``waypoints`` as an (n, 2) array in metres).
"""
from __future__ import annotations

from typing import Any, Callable, Iterable, List, Optional, Union

from . import _core
from .errors import DexploreError

PeerPlan = _core.PeerPlan
RelayContext = _core.RelayContext
RelayChoice = _core.RelayChoice
OneHopRelay = _core.OneHopRelay
FloodLatestRelay = _core.FloodLatestRelay
HopLimitedRelay = _core.HopLimitedRelay
ByteBudgetRelay = _core.ByteBudgetRelay
AdaptiveGossipRelay = _core.AdaptiveGossipRelay
encoded_plan_size = _core.encoded_plan_size

BUILTIN_NAMES = tuple(_core.relay_policy_names())
"""Names of the C++ built-ins, for strings like ``"hop-limited:3"``, ``"byte-budget:1500"`` or ``"adaptive-gossip:8"``."""


class RelayPolicy(_core.RelayPolicy):
    """Base class of Python relay policies: implement :meth:`select` (and optionally :meth:`name`)."""

    def __init__(self) -> None:
        _core.RelayPolicy.__init__(self)

    def name(self) -> str:
        """Short name, recorded in the comms statistics."""
        return type(self).__name__

    def select(self, ctx: RelayContext) -> Union[RelayChoice, Iterable[int], None]:
        """What robot ``ctx.robot_id`` broadcasts now.

        Return a :class:`RelayChoice`, or indices into ``ctx.stored`` to forward
        (the own plan is then sent too, if there is one), or None (own plan only).
        """
        raise NotImplementedError("a RelayPolicy subclass must implement select(ctx)")


class FunctionRelay(RelayPolicy):
    """Adapts a function ``fn(ctx) -> RelayChoice | indices | None`` to a relay policy."""

    def __init__(self, fn: Callable[[RelayContext], Any], name: Optional[str] = None) -> None:
        super().__init__()
        if not callable(fn):
            raise DexploreError(f"FunctionRelay needs a callable, got {type(fn).__name__}")
        self._fn = fn
        self._name = name or getattr(fn, "__name__", "function")

    def name(self) -> str:
        return self._name

    def select(self, ctx: RelayContext):
        return self._fn(ctx)


def one_hop() -> OneHopRelay:
    """The own plan only."""
    return OneHopRelay()


def flood_latest() -> FloodLatestRelay:
    """The own plan and every stored (newest per source) plan: the paper's MH."""
    return FloodLatestRelay()


def hop_limited(hop_limit: int) -> HopLimitedRelay:
    """Stored plans that have made fewer than ``hop_limit`` relays (0 = one-hop)."""
    return _checked(lambda: HopLimitedRelay(int(hop_limit)))


def byte_budget(bytes_per_s: float) -> ByteBudgetRelay:
    """At most ``bytes_per_s`` LCM bytes broadcast per robot and second (own plan first, then the freshest)."""
    return _checked(lambda: ByteBudgetRelay(float(bytes_per_s)))


def adaptive_gossip(relayers: float) -> AdaptiveGossipRelay:
    """Each stored plan with probability min(1, ``relayers`` / neighbours): about ``relayers`` relays per
    neighbourhood in a dense cluster, flooding where robots have at most ``relayers`` neighbours."""
    return _checked(lambda: AdaptiveGossipRelay(float(relayers)))


def as_relay_policy(spec: Any, hop_limit: Optional[int] = None, bytes_per_s: Optional[float] = None,
                    relayers: Optional[float] = None):
    """A relay policy object from a spec.

    ``spec`` is a built-in name (``"one-hop"``, ``"flood-latest"``, ``"hop-limited"``,
    ``"byte-budget"``, ``"adaptive-gossip"``, optionally with its argument:
    ``"hop-limited:3"``, ``"byte-budget:1500"``, ``"adaptive-gossip:8"``), a relay
    policy object (C++ built-in or a :class:`RelayPolicy` subclass instance), or a
    function ``f(ctx)``. ``hop_limit`` (relays), ``bytes_per_s`` and ``relayers`` are
    the defaults for bare names (else those of GossipParams).
    """
    if isinstance(spec, _core.RelayPolicy):
        return spec
    if isinstance(spec, str):  # the C++ reads the spec (ParseRelayPolicySpec), as dexplored does
        defaults = _core.GossipParams()
        k = defaults.hop_limit if hop_limit is None else hop_limit
        budget = defaults.bytes_per_s if bytes_per_s is None else bytes_per_s
        copies = defaults.relayers if relayers is None else relayers
        return _checked(lambda: _core.make_relay_policy(spec.strip(), int(k), float(budget), float(copies)))
    if callable(spec):
        return FunctionRelay(spec)
    raise DexploreError(f"relay_policy must be a name, a dexplore.relay.RelayPolicy or a function, "
                        f"got {type(spec).__name__}")


def validate_relay_policy(spec: Any) -> None:
    """Raise DexploreError if ``spec`` cannot become a relay policy (None is fine: the method's own)."""
    if spec is not None:
        as_relay_policy(spec)


def install_relay_policy(episode, spec: Any, hop_limit: Optional[int] = None,
                         bytes_per_s: Optional[float] = None, relayers: Optional[float] = None):
    """Install a relay policy in a live DMCE episode (``dexplore.build_episode``); returns the policy.

    Raises DexploreError if the episode's method exchanges no plans (mcts, baselines).
    """
    policy = as_relay_policy(spec, hop_limit=hop_limit, bytes_per_s=bytes_per_s, relayers=relayers)
    _checked(lambda: _core.set_relay_policy(episode, policy))
    return policy


def comms_stats(episode) -> Optional[dict]:
    """Plan-exchange totals of an episode (messages, bytes, accepted, relayed, rejected by reason), or None."""
    return _core.comms_stats(episode)


def _checked(make: Callable[[], Any]):
    try:
        return make()
    except ValueError as err:
        raise DexploreError(str(err)) from None


__all__: List[str] = [
    "AdaptiveGossipRelay", "BUILTIN_NAMES", "ByteBudgetRelay", "FloodLatestRelay", "FunctionRelay", "HopLimitedRelay",
    "OneHopRelay", "PeerPlan", "RelayChoice", "RelayContext", "RelayPolicy", "adaptive_gossip", "as_relay_policy",
    "byte_budget", "comms_stats", "encoded_plan_size", "flood_latest", "hop_limited", "install_relay_policy",
    "one_hop", "validate_relay_policy",
]
