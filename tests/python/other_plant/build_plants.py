"""Builds the two PythonFMU plants into a directory (default: target/fmu/other_plant)."""

import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[2]


def build(out: Path | None = None) -> dict[str, Path]:
    from pythonfmu import FmuBuilder

    out = Path(out or ROOT / "target" / "fmu" / "other_plant")
    out.mkdir(parents=True, exist_ok=True)
    fmus = {}
    for script, extra in [("point_mass_plant.py", []), ("point_mass_plant_no_velocity.py", ["point_mass_plant.py"])]:
        path = FmuBuilder.build_FMU(HERE / script, dest=out, project_files=[HERE / e for e in extra])
        fmus[Path(script).stem] = Path(path)
    return fmus


if __name__ == "__main__":
    for k, v in build(Path(sys.argv[1]) if len(sys.argv) > 1 else None).items():
        print(k, v)
