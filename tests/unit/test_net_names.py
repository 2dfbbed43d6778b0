"""The nets' order and labels, shared by the tables and the figures."""

from mcng.experiment.net_names import net_label, ordered_nets


def test_the_papers_nets_come_first_then_the_others_alphabetically():
    nets = ["mcng2_smoothed", "mcng1_n10", "mcng2", "ng_n80", "ng", "mcng1", "mcng2"]
    assert ordered_nets(nets) == ["ng", "mcng1", "mcng2", "mcng1_n10", "mcng2_smoothed",
                                  "ng_n80"]


def test_a_net_without_a_label_is_shown_by_its_name():
    assert net_label("mcng1") == "mcNG1" and net_label("ng_n10") == "ng_n10"
