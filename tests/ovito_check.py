#!/usr/bin/env python3
"""Checks that a LAMMPS `dump custom` file opens in OVITO with the expected particle properties.

usage: ovito_check.py DUMP --atoms N --frames K      (DUMP may be gzip-compressed, NAME.gz)

OVITO must map the LAMMPS column names onto its standard properties (Particle Identifier,
Particle Type, Position, Velocity, Force, Radius, Angular Velocity, Torque), see every frame and
every particle, and read the same numbers as the text (checked for the first and last frames
against a plain parse of the file). Prints what it found; exits 1 on any mismatch.
"""
import argparse
import gzip
import sys

from ovito.io import import_file

EXPECTED = {
    "Particle Identifier": ["id"],
    "Particle Type": ["type"],
    "Position": ["x", "y", "z"],
    "Velocity": ["vx", "vy", "vz"],
    "Force": ["fx", "fy", "fz"],
    "Radius": ["radius"],
    "Angular Velocity": ["omegax", "omegay", "omegaz"],
    "Torque": ["tqx", "tqy", "tqz"],
}


def text_frames(path):
    """Plain parse: list of (columns, {id: row}) per frame."""
    opener = gzip.open if path.endswith(".gz") else open  # lmp's and csh-dem's NAME.gz
    frames, lines = [], opener(path, "rt").read().splitlines()
    i = 0
    while i < len(lines):
        assert lines[i].startswith("ITEM: TIMESTEP"), lines[i]
        n = int(lines[i + 3])
        cols = lines[i + 8].split()[2:]
        rows = {}
        for line in lines[i + 9 : i + 9 + n]:
            vals = [float(w) for w in line.split()]
            rows[int(vals[cols.index("id")])] = vals
        frames.append((cols, rows))
        i += 9 + n
    return frames


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("dump")
    ap.add_argument("--atoms", type=int, required=True)
    ap.add_argument("--frames", type=int, required=True)
    args = ap.parse_args()
    errors = []
    pipeline = import_file(args.dump)
    nframes = pipeline.source.num_frames
    print(f"ovito: {nframes} frames")
    if nframes != args.frames:
        errors.append(f"{nframes} frames, expected {args.frames}")
    text = text_frames(args.dump)
    for k in sorted({0, nframes - 1}):
        data = pipeline.compute(k)
        props = list(data.particles.keys())
        print(f"ovito frame {k}: {data.particles.count} particles, properties {props}")
        if data.particles.count != args.atoms:
            errors.append(f"frame {k}: {data.particles.count} particles, expected {args.atoms}")
        cols, rows = text[k]
        ids = list(data.particles["Particle Identifier"])
        for name, columns in EXPECTED.items():
            if name not in props:
                errors.append(f"frame {k}: property {name} missing")
                continue
            values = data.particles[name]
            worst = 0.0
            for row, pid in enumerate(ids):
                ref = rows[int(pid)]
                got = values[row] if len(columns) > 1 else [values[row]]
                for c, g in zip(columns, got):
                    r = ref[cols.index(c)]
                    worst = max(worst, abs(float(g) - r) / max(abs(r), 1e-300))
            print(f"  {name:20s} worst relative difference to the text {worst:.2e}")
            if worst > 1e-12:
                errors.append(f"frame {k}: {name} differs from the text by {worst:.2e}")
    for e in errors:
        print("ERROR:", e)
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main())
