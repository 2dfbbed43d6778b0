"""Matplotlib figures of the replication, one module per subject.

Figures are drawn with the non-interactive Agg backend and saved with
:func:`mcng.common.io.save_figure`.
"""

import matplotlib

matplotlib.use("Agg")
