#!/usr/bin/python3
"""Plot any columns of any flexmb runs (matplotlib), against t, with units in the labels.

  tools/plot.py RUN.csv [MORE.csv ...] COL [COL ...] [-o PNG] [--x COL] [--title T]

Several CSVs are overlaid (one line style per run, one colour per column). Angles (x-y-z
Euler angles, joint and wing-hinge angles, their rates) are drawn in degrees, tip deflections
in mm; other columns in SI units (conventions §1). Without -o the plot opens in a window.
"""
import argparse
import csv
import os
import re

UNITS = [(r"^t$", "s", 1), (r"^(alpha|beta|gamma)\d+$|^theta\d+$|^q\d+$|^target_(alpha|beta|gamma)$|^ee_(alpha|beta|gamma)$|^phi$", "deg", 57.29577951308232),
         (r"^d((alpha|beta|gamma)\d+|theta\d+|q\d+)$", "deg/s", 57.29577951308232),
         (r"^tip\d+_y$", "mm", 1e3), (r"^[xyz]\d+$|^ee_[xyz]$|^target_[xyz]$|^contact_depth$|^clearance_min$", "m", 1),
         (r"^d[xyz]\d+$", "m/s", 1), (r"^momentum_", "kg m/s", 1), (r"^angmom_", "kg m^2/s", 1),
         (r"^energy_|^work_", "J", 1), (r"^tau_", "N m", 1), (r"^contact_force$", "N", 1), (r"^a\d+_\d+$", "modal", 1),
         (r"^da\d+_\d+$", "modal/s", 1)]


def unit(col):
    for pat, u, s in UNITS:
        if re.search(pat, col):
            return u, s
    return "", 1


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("items", nargs="+", help="CSV files, then column names")
    ap.add_argument("-o", "--output")
    ap.add_argument("--x", default="t")
    ap.add_argument("--title", default="")
    a = ap.parse_args()
    files = [s for s in a.items if s.endswith(".csv") or s.endswith(".partial")]
    cols = [s for s in a.items if s not in files]
    if not files or not cols:
        raise SystemExit("plot.py: give RUN.csv and at least one column (see --help)")
    import matplotlib
    if a.output:
        matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    units = sorted(set(unit(c)[0] for c in cols))
    fig, axes = plt.subplots(len(units), 1, figsize=(10, 3.2 * len(units) + 0.8), sharex=True, squeeze=False)
    styles = ["-", "--", ":", "-."]
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    xu, xs = unit(a.x)
    for fi, f in enumerate(files):
        with open(f) as fp:
            rows = list(csv.DictReader(r for r in fp if not r.startswith("#")))
        if not rows:
            raise SystemExit("plot.py: %s has no rows" % f)
        for ci, c in enumerate(cols):
            if c not in rows[0]:
                import difflib
                near = difflib.get_close_matches(c, rows[0].keys(), 1)
                raise SystemExit("plot.py: %s has no column '%s'%s" % (f, c, "; did you mean '%s'?" % near[0] if near else ""))
            u, s = unit(c)
            ax = axes[units.index(u)][0]
            label = c + (" (%s)" % os.path.basename(f) if len(files) > 1 else "")
            ax.plot([float(r[a.x]) * xs for r in rows], [float(r[c]) * s for r in rows], styles[fi % 4],
                    color=colours[ci % len(colours)], lw=1.5, label=label)
    for u, row in zip(units, axes):
        row[0].set_ylabel(u or "value")
        row[0].grid(alpha=0.3)
        row[0].legend(loc="upper left", bbox_to_anchor=(1.01, 1), fontsize=9, frameon=False)
    axes[-1][0].set_xlabel("%s (%s)" % (a.x, xu) if xu else a.x)
    fig.suptitle(a.title or ", ".join(os.path.basename(f) for f in files))
    fig.tight_layout()
    if a.output:
        fig.savefig(a.output, dpi=110)
        print("plot.py: %s" % a.output)
    else:
        plt.show()


if __name__ == "__main__":
    main()
