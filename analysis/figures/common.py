"""What every figure module shares: pyplot without a display, atomic saving of a figure
and its table, the labels of the Z conventions."""


from analysis.io.atomic import atomic_path
from analysis.io.table import write_rows
from analysis.observables.contacts import Z_CONVENTIONS as Z_LABELS  # noqa: F401 (the figures' labels)


def pyplot():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def save_figure(plt, fig, png, table, header, rows):
    """Write the figure and the table of its numbers, each under a temporary name."""
    with atomic_path(png) as tmp:
        fig.savefig(tmp, dpi=120, format="png")
    plt.close(fig)
    write_rows(table, header, rows)


def write_table_markdown(path, header, rows, caption):
    with atomic_path(path) as tmp:
        with open(tmp, "w") as fh:
            fh.write(caption + "\n\n| " + " | ".join(header) + " |\n")
            fh.write("|" + "---|" * len(header) + "\n")
            for r in rows:
                fh.write("| " + " | ".join(f"{v:.4g}" if isinstance(v, float) else str(v)
                                           for v in r) + " |\n")
