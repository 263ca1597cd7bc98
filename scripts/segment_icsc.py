#!/usr/bin/python3
# SPDX-License-Identifier: Apache-2.0
"""Hand-run measurement of `mpgc segment` on real kinesthetic recordings (issue 28 item 4).

The data are the test-data of Figueroa & Billard's ICSC-HMM (github.com/nbfigueroa/ICSC-HMM,
SimPL-2.0): carrot grating (12 recordings of a 7-D end-effector pose, CarrotGrating_robot.mat)
and peeling (the two recordings of proc-data-noObj.mat; the active arm's 7-D pose), each with
their per-sample true labels (True_states). Their dough-rolling files are not in the stored copy
of the repository (absent from its snapshot), so rolling is not measured.

Nothing here is run by the tests and no third-party data is committed: the script takes the path
of the fetched repository, converts every recording to the segment CSV format (a `time` column at
the sampling rate, 100 Hz as their loaders' dt = 1/100, and one column per DOF), runs
`mpgc segment`, compares the result with their labels and draws the recordings with
`mpgc report --recordings ... --segmentation ...`.

Measured per data set (docs/segmentation.md, "Real recordings"):
  * K found against the number of distinct true labels, segments found against true segments;
  * boundary F1 as bench_segment measures it (a found interior boundary matches an unmatched
    true one within 5 % of the duration of the true segment it ends, greedy in order), with its
    precision and recall;
  * the adjusted Rand index of the per-sample labels;
  * the Hamming distance of their metrics/mapSequence2Truth.m (the fraction of samples
    mislabelled after the optimal one-to-one matching of found to true labels; unmatched found
    labels count as wrong), the number their README and figs/Results*.txt report;
  * "merged": the same boundary F1 after each found primitive is renamed to the true label it
    overlaps most and equal neighbours are merged (their labels are coarser than strokes).

Usage:
  /usr/bin/python3 scripts/segment_icsc.py DATA [--mpgc build/tools/mpgc/mpgc] [--out DIR]
      [--datasets grating,peeling] [--rate 100] [--subsample N] [-- MPGC-SEGMENT-FLAGS...]

DATA is a checkout of nbfigueroa/ICSC-HMM, its test-data/ folder, or a bare git directory of it
(as the `fetch` tool leaves it; test-data/ is then extracted with `git archive`). Needs
python3-scipy and python3-numpy (Debian). Writes under --out (default build/icsc):
DATASET/recordings/*.csv, DATASET/seg/ (the output of mpgc segment), DATASET/report.html and
results.md (the table).
"""
import argparse
import io
import json
import os
import subprocess
import sys
import tarfile
import time

import numpy as np
import scipy.io
from scipy.optimize import linear_sum_assignment

POSE = ["x", "y", "z", "qi", "qj", "qk", "qw"]


def find_test_data(data, out):
    """The test-data folder inside DATA (a checkout, test-data itself or a bare git dir)."""
    for cand in (os.path.join(data, "test-data"), data):
        if os.path.isdir(os.path.join(cand, "Grating")):
            return cand
    if os.path.isfile(os.path.join(data, "HEAD")) and os.path.isdir(os.path.join(data, "objects")):
        dest = os.path.join(out, "src")
        os.makedirs(dest, exist_ok=True)
        paths = ["test-data/Grating/CarrotGrating_robot.mat",
                 "test-data/Peeling/proc-data-noObj.mat"]
        blob = subprocess.run(["git", "--git-dir", data, "archive", "HEAD"] + paths,
                              check=True, capture_output=True).stdout
        with tarfile.open(fileobj=io.BytesIO(blob)) as tar:
            for member in tar.getmembers():  # only the two regular files asked for
                if member.isfile() and member.name in paths:
                    tar.extract(member, dest)
        return os.path.join(dest, "test-data")
    sys.exit(f"segment_icsc.py: {data}: no test-data/Grating in it (a checkout of "
             "nbfigueroa/ICSC-HMM, its test-data or a bare git directory)")


def continuous_quaternions(q):
    """q and -q are one rotation: flip samples so that neighbours agree in sign."""
    q = q.copy()
    flips = 0
    for t in range(1, len(q)):
        if np.dot(q[t], q[t - 1]) < 0:
            q[t:] *= -1
            flips += 1
    return q, flips


def load(test_data, name):
    """[(T x 7 pose, T labels)] of a data set."""
    if name == "grating":
        m = scipy.io.loadmat(os.path.join(test_data, "Grating", "CarrotGrating_robot.mat"))
        return [(np.asarray(x, float), np.asarray(z).ravel().astype(int))
                for x, z in zip(m["Data"][0], m["True_states"][0])]
    if name == "peeling":
        m = scipy.io.loadmat(os.path.join(test_data, "Peeling", "proc-data-noObj.mat"))
        return [(np.asarray(x, float)[:7].T, np.asarray(z).ravel().astype(int))
                for x, z in zip(m["Data_noObj"][0], m["True_states_noObj"][0])]
    sys.exit(f"segment_icsc.py: unknown data set '{name}' (grating, peeling)")


def runs(z):
    """Boundaries (first 0, last T - 1) and labels of the runs of equal labels."""
    cuts = [0] + [t for t in range(1, len(z)) if z[t] != z[t - 1]]
    return cuts + [len(z) - 1], [int(z[c]) for c in cuts]


def boundary_f1(truth, found):
    """bench_segment's F1, with the matched count."""
    used = [False] * len(truth)
    tp = 0
    for f in found[1:-1]:
        for i in range(1, len(truth) - 1):
            if not used[i] and abs(f - truth[i]) <= 0.05 * (truth[i] - truth[i - 1]):
                used[i] = True
                tp += 1
                break
    nt, nf = len(truth) - 2, len(found) - 2
    return (1.0 if nt + nf == 0 else 2.0 * tp / (nt + nf)), tp, nt, nf


def sample_labels(bounds, labels):
    """Per-sample labels; a boundary sample goes to the later segment (as bench_segment)."""
    out = []
    for i in range(len(labels)):
        end = bounds[i + 1] + (1 if i + 2 == len(bounds) else 0)
        out += [labels[i]] * (end - bounds[i])
    return np.array(out)


def ari(a, b):
    """Adjusted Rand index (Hubert and Arabie 1985)."""
    _, ia = np.unique(a, return_inverse=True)
    _, ib = np.unique(b, return_inverse=True)
    n = np.zeros((ia.max() + 1, ib.max() + 1))
    np.add.at(n, (ia, ib), 1)
    c2 = lambda x: (x * (x - 1) / 2).sum()
    sum_ij, sum_a, sum_b, total = c2(n), c2(n.sum(1)), c2(n.sum(0)), c2(np.array([len(a)]))
    expected = sum_a * sum_b / total
    top = 0.5 * (sum_a + sum_b)
    return 1.0 if top == expected else (sum_ij - expected) / (top - expected)


def hamming(truth, found):
    """mapSequence2Truth.m: mislabelled fraction after the optimal one-to-one matching."""
    ut, it = np.unique(truth, return_inverse=True)
    uf, jf = np.unique(found, return_inverse=True)
    overlap = np.zeros((len(uf), len(ut)))
    np.add.at(overlap, (jf, it), 1)
    rows, cols = linear_sum_assignment(-overlap)
    return 1.0 - overlap[rows, cols].sum() / len(truth)


def merged(bounds, labels, truth_samples):
    """Found segments renamed to the true label they overlap most; equal neighbours merged."""
    z = sample_labels(bounds, labels)
    name = {}
    for k in set(labels):
        vals, counts = np.unique(truth_samples[z == k], return_counts=True)
        name[k] = int(vals[np.argmax(counts)])
    out_b, out_l = [bounds[0]], []
    for i, k in enumerate(labels):
        if out_l and out_l[-1] == name[k]:
            out_b[-1] = bounds[i + 1]
        else:
            out_l.append(name[k])
            out_b.append(bounds[i + 1])
    return out_b


def write_csv(path, x, rate, step):
    t = np.arange(0, len(x), step) / rate
    rows = x[::step]
    with open(path, "w") as f:
        f.write("time," + ",".join(POSE) + "\n")
        for ti, r in zip(t, rows):
            f.write(f"{ti:.4f}," + ",".join(f"{v:.7g}" for v in r) + "\n")


def measure(name, data, args, extra, out_rows):
    base = os.path.join(args.out, name)
    rec_dir = os.path.join(base, "recordings")
    os.makedirs(rec_dir, exist_ok=True)
    paths, truths, flips = [], [], 0
    for i, (x, z) in enumerate(data):
        x = x.copy()
        x[:, 3:7], f = continuous_quaternions(x[:, 3:7])
        flips += f
        path = os.path.join(rec_dir, f"{name}_{i + 1:02}.csv")
        write_csv(path, x, args.rate, args.subsample)
        paths.append(path)
        truths.append(z[::args.subsample])
    seg_dir = os.path.join(base, "seg")
    cmd = [args.mpgc, "segment", *paths, "-o", seg_dir, *extra]
    start = time.monotonic()
    subprocess.run(cmd, check=True)
    seconds = time.monotonic() - start
    with open(os.path.join(seg_dir, "segmentation.json")) as f:
        seg = json.load(f)
    subprocess.run([args.mpgc, "report", "-o", os.path.join(base, "report.html"), "--recordings",
                    *paths, "--segmentation", os.path.join(seg_dir, "segmentation.json")],
                   check=True)
    tp = nt = nf = mtp = mnt = mnf = 0
    all_true, all_found = [], []
    for z, rec in zip(truths, seg["recordings"]):
        tb, _ = runs(z)
        fb, fl = rec["boundaries"], rec["labels"]
        _, a, b, c = boundary_f1(tb, fb)
        tp, nt, nf = tp + a, nt + b, nf + c
        _, a, b, c = boundary_f1(tb, merged(fb, fl, z))
        mtp, mnt, mnf = mtp + a, mnt + b, mnf + c
        all_true.append(z)
        all_found.append(sample_labels(fb, fl))
    zt, zf = np.concatenate(all_true), np.concatenate(all_found)
    f1 = 2 * tp / (nt + nf) if nt + nf else 1.0
    mf1 = 2 * mtp / (mnt + mnf) if mnt + mnf else 1.0
    row = {
        "data": name, "recordings": len(data), "samples": int(len(zt)),
        "K true": len(np.unique(zt)), "K found": seg["K"],
        "segments true": nt + len(data), "segments found": nf + len(data),
        "F1": f1, "precision": tp / nf if nf else 1.0, "recall": tp / nt if nt else 1.0,
        "F1 merged": mf1, "ARI": ari(zt, zf), "Hamming": hamming(zt, zf),
        "seconds": seconds, "quaternion flips": flips,
    }
    out_rows.append(row)
    print(json.dumps(row), file=sys.stderr)


def main():
    argv = sys.argv[1:]
    extra = []
    if "--" in argv:
        extra = argv[argv.index("--") + 1:]
        argv = argv[:argv.index("--")]
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("data", help="nbfigueroa/ICSC-HMM: a checkout, its test-data or a bare git dir")
    p.add_argument("--mpgc", default="build/tools/mpgc/mpgc")
    p.add_argument("--out", default="build/icsc")
    p.add_argument("--datasets", default="grating,peeling")
    p.add_argument("--rate", type=float, default=100.0, help="sampling rate of the data, Hz")
    p.add_argument("--subsample", type=int, default=1, help="keep every N-th sample")
    args = p.parse_args(argv)
    if args.subsample < 1:
        sys.exit("segment_icsc.py: --subsample must be >= 1")
    os.makedirs(args.out, exist_ok=True)
    test_data = find_test_data(args.data, args.out)
    rows = []
    for name in args.datasets.split(","):
        data = load(test_data, name)
        measure(name, data, args, extra, rows)
    cols = ["data", "recordings", "samples", "K true", "K found", "segments true",
            "segments found", "F1", "precision", "recall", "F1 merged", "ARI", "Hamming",
            "seconds"]
    lines = ["| " + " | ".join(cols) + " |", "|" + "---|" * len(cols)]
    for r in rows:
        lines.append("| " + " | ".join(f"{r[c]:.3f}" if isinstance(r[c], float) else str(r[c])
                                       for c in cols) + " |")
    table = "\n".join(lines) + "\n"
    with open(os.path.join(args.out, "results.md"), "w") as f:
        f.write(table)
    print(table, end="")


if __name__ == "__main__":
    main()
