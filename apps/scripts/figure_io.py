"""Writing figures the way the toolkit writes every output: to a temporary
file beside the target, then renamed, so a killed plot never leaves half a
PNG behind. Imported by the plot_*.py scripts (their folder is on sys.path
when they run)."""

import os


def save_figure(fig, path, dpi=110):
    """Lay out `fig`, write it atomically to `path` (PNG) and close it."""
    import matplotlib.pyplot as plt

    fig.tight_layout()
    folder, name = os.path.split(path)
    tmp = os.path.join(folder, "." + name + ".tmp.png")
    fig.savefig(tmp, dpi=dpi)
    os.replace(tmp, path)
    plt.close(fig)
