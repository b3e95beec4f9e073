"""What the plot scripts share: matplotlib without a display, CSV cells as numbers, and figures
written atomically (a temporary file, then a rename), so that a killed script leaves no half
PNG. Imported by the plot_*.py scripts beside it."""
import csv
import math
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402,F401  (re-exported to the scripts)


def number(text):
    """A cell as a float; NaN for an empty, null or unreadable cell."""
    try:
        return float(text)
    except (TypeError, ValueError):
        return math.nan


def read_rows(path):
    """A CSV file's rows as dicts; None when the file does not exist."""
    if not os.path.exists(path):
        return None
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def save(fig, out, dpi=120):
    """Write the figure to `out` atomically and close it."""
    fig.savefig(out + ".tmp.png", dpi=dpi)
    os.replace(out + ".tmp.png", out)
    plt.close(fig)
    return out
