"""Command line of dembreak.calibrate: fit a material-file section from a CSV file.

  python3 -m dembreak.calibrate fracture-energy --data F.csv   (size_m,fracture_energy_J_per_kg)
  python3 -m dembreak.calibrate t10 --data F.csv --material M.json
                                        (size_m,specific_energy_J_per_kg,t10_percent)
  python3 -m dembreak.calibrate damage --data F.csv --material M.json
                                        (size_m,specific_energy_J_per_kg,impact,survivors)
  python3 -m dembreak.calibrate appearance --data F.csv
                                        (t10_percent,t2_percent,t4_percent,t25_percent,...)

Prints one JSON object: the fitted parameters under their material-file names, ci95 with
[low, high] for each, the goodness of fit, the method and n. Bad data exit 2 with a message.
"""

from __future__ import annotations

import argparse
import csv
import sys

import numpy as np

from .. import _core
from . import DataError, appearance, damage, fracture_energy, t10

COLUMNS = {
    "fracture-energy": ["size_m", "fracture_energy_J_per_kg"],
    "t10": ["size_m", "specific_energy_J_per_kg", "t10_percent"],
    "damage": ["size_m", "specific_energy_J_per_kg", "impact", "survivors"],
    "appearance": ["t10_percent", "t2_percent", "t4_percent", "t25_percent", "t50_percent",
                   "t75_percent"],
}


def read_columns(path: str, names: list[str]) -> dict[str, np.ndarray]:
    """The named columns of a CSV file with a header row, as float arrays."""
    try:
        with open(path, newline="") as f:
            reader = csv.DictReader(f)
            header = [h.strip() for h in (reader.fieldnames or [])]
            missing = [n for n in names if n not in header]
            if missing:
                raise DataError(f"{path}: missing column(s) {', '.join(missing)} "
                                f"(header: {','.join(header) or 'none'}; expected "
                                f"{','.join(names)})")
            out = {n: [] for n in names}
            for line, row in enumerate(reader, start=2):
                row = {k.strip(): v for k, v in row.items() if k is not None}
                for n in names:
                    text = (row.get(n) or "").strip()
                    try:
                        out[n].append(float(text))
                    except ValueError:
                        raise DataError(f"{path}: line {line}: {n} = '{text}' is not a "
                                        "number") from None
    except OSError as err:
        raise DataError(f"{path}: cannot read the file ({err.strerror})") from None
    if not out[names[0]]:
        raise DataError(f"{path}: no data rows")
    return {n: np.array(v) for n, v in out.items()}


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python3 -m dembreak.calibrate",
                                     description="Fit dembreak material parameters from data.")
    sub = parser.add_subparsers(dest="command", required=True)
    fe = sub.add_parser("fracture-energy", help="e_inf, d0, phi, sigma_inf from fracture energies")
    fe.add_argument("--truncation", default="none",
                    help="III.1 truncation the data were drawn with, or 'none' (default: "
                    "measured data, untruncated II.1)")
    fe.add_argument("--size-effect-of-sigma", action="store_true", help="fit d_star and theta too")
    for name in ("t10", "damage"):
        p = sub.add_parser(name, help=f"{name} parameters; needs the material's fracture energy")
        p.add_argument("--material", required=True, help="material file (JSON)")
    sub.add_parser("appearance", help="(Z_n, W_n) from t_n against t10")
    for p in sub.choices.values():
        p.add_argument("--data", required=True, help="CSV file with a header row")
    args = parser.parse_args(argv)
    try:
        cols = read_columns(args.data, COLUMNS[args.command])
        if args.command == "fracture-energy":
            trunc = None if args.truncation.lower() == "none" else float(args.truncation)
            fit = fracture_energy(cols["size_m"], cols["fracture_energy_J_per_kg"],
                                  truncation=trunc, size_effect_of_sigma=args.size_effect_of_sigma)
        elif args.command == "appearance":
            fit = appearance(cols["t10_percent"],
                             np.column_stack([cols[n] for n in COLUMNS["appearance"][1:]]))
        else:
            material = _core.Material.from_file(args.material)
            if args.command == "t10":
                fit = t10(cols["size_m"], cols["specific_energy_J_per_kg"], cols["t10_percent"],
                          material)
            else:
                fit = damage(cols["size_m"], cols["specific_energy_J_per_kg"], cols["impact"],
                             cols["survivors"], material)
    except (DataError, ValueError) as err:  # DataError, InvalidParameter, ParseError, float()
        print(f"dembreak.calibrate {args.command}: {err}", file=sys.stderr)
        return 2
    print(fit.to_json())
    return 0


if __name__ == "__main__":
    sys.exit(main())
