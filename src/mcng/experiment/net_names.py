"""The nets' names as tables and figures show them: their order and their labels.

The paper's three nets come first, in its order (NG, mcNG1, mcNG2); every other net (the
smoothed rule's, a sweep's size variants ``{net}_n{N}``) follows, alphabetically.  A net
without a label is shown by its configured name.
"""

from __future__ import annotations

from collections.abc import Iterable

NET_ORDER = ("ng", "mcng1", "mcng2")
NET_LABELS = {"ng": "NG", "mcng1": "mcNG1", "mcng2": "mcNG2",
              "mcng1_smoothed": "mcNG1 smoothed", "mcng2_smoothed": "mcNG2 smoothed",
              "perfect": "perfect map"}


def net_label(net: str) -> str:
    """How a figure names ``net``: the paper's spelling, or the configured name."""
    return NET_LABELS.get(net, net)


def net_sort_key(net: str) -> tuple[int, str]:
    """Sorts the paper's nets first, in its order, then every other net alphabetically."""
    return (NET_ORDER.index(net), "") if net in NET_ORDER else (len(NET_ORDER), str(net))


def ordered_nets(nets: Iterable[str]) -> list[str]:
    """``nets`` without repeats, in the order of :func:`net_sort_key`."""
    return sorted(dict.fromkeys(nets), key=net_sort_key)
