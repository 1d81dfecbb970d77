"""The league as a figure (docs/cec2013.md): entries x functions heatmaps of the peak ratio.

Left: PR per function averaged over the five accuracy levels, one number per cell;
right: PR per function and accuracy level (five narrow columns per function, 1e-1 to
1e-5 from left to right). Rows are the entries with per-cell values in ranking order,
labelled with their rank (GECCO 2016-2019 entries have a mean only and are left out);
missing functions grey; the entries of the input folders and rlns's own in colour.
"""

from __future__ import annotations

import io

import numpy as np
import pandas as pd

from rlns.league.data import LEVELS
from rlns.problems.cec2013 import FUNCTIONS

LABEL_COLOURS = {"yours": "#c0392b", "rlns": "#1f4e9c", "published": "black"}


def heatmap_png(cells: pd.DataFrame, ranks: pd.Series, title: str) -> bytes:
    """The PNG bytes of the figure for ``cells`` (per-cell frame), rows in the order of
    ``ranks`` (entry -> rank, NA when unranked), each labelled ``rank. entry``."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    entries = [e for e in ranks.index if e in set(cells["entry"])]
    labels = [e if pd.isna(ranks[e]) else f"{ranks[e]}. {e}" for e in entries]
    kinds = cells.drop_duplicates("entry").set_index("entry")["kind"]
    by_level = cells.pivot_table(index="entry", columns=["function", "accuracy"], values="PR", aggfunc="first")
    full = pd.MultiIndex.from_product([list(FUNCTIONS), LEVELS], names=["function", "accuracy"])
    by_level = by_level.reindex(index=entries, columns=full)
    mean = by_level.T.groupby(level="function").mean().T  # NaN where the function is missing
    height = 1.2 + 0.22 * len(entries)
    fig, (left, right) = plt.subplots(1, 2, figsize=(20, height), gridspec_kw={"width_ratios": [1, 1.25]}, layout="constrained")
    cmap = matplotlib.colormaps["viridis"].with_extremes(bad="#d9d9d9")
    image = None
    for ax, values, step in ((left, mean.to_numpy(), 1), (right, by_level.to_numpy(), len(LEVELS))):
        image = ax.imshow(np.ma.masked_invalid(values), cmap=cmap, vmin=0, vmax=1, aspect="auto", interpolation="nearest")
        ax.set_xticks(np.arange(len(FUNCTIONS)) * step + (step - 1) / 2, [f"F{k}" for k in FUNCTIONS], fontsize=8)
        ax.set_yticks(range(len(entries)), labels, fontsize=8)
        for tick, entry in zip(ax.get_yticklabels(), entries):
            tick.set_color(LABEL_COLOURS.get(kinds[entry], "black"))
            tick.set_fontweight("normal" if kinds[entry] == "published" else "bold")
        for boundary in np.arange(1, len(FUNCTIONS)) * step - 0.5:
            ax.axvline(boundary, color="white", linewidth=0.8 if step > 1 else 0.4)
        ax.tick_params(top=True, labeltop=True, bottom=True, labelbottom=True)
    for (i, j), v in np.ndenumerate(mean.to_numpy()):
        if np.isfinite(v):
            text = f"{v:.2f}"
            left.text(j, i, "1" if text == "1.00" else text[1:], ha="center", va="center", fontsize=6,
                      color="black" if v > 0.6 else "white")  # fmt: skip
    left.set_title("PR averaged over the five accuracy levels", fontsize=10)
    right.set_title("PR per accuracy level (each function: 1e-1 ... 1e-5, left to right)", fontsize=10)
    fig.suptitle(f"{title}\nrows by mean PR; grey: function not run; labels: red = your runs, blue = rlns, black = published", fontsize=11)
    fig.colorbar(image, ax=right, shrink=min(1.0, 12 / max(len(entries), 1)), label="peak ratio")
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=110)
    plt.close(fig)
    return buffer.getvalue()
