"""Packs jsbsim_plant.py into JsbsimPlant.fmu with PythonFMU (default: target/fmu/).

    .venv/bin/python fmus/jsbsim-plant/build.py [--out DIR]

fmu-build runs this after the Rust FMUs when .venv exists. The FMU runs the Python of the
process that loads it (fmpy in .venv), which must have the pinned jsbsim package.
"""

import argparse
import os
import re
import sys
import zipfile
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[1]


def build(out: Path) -> Path:
    from pythonfmu import FmuBuilder

    out.mkdir(parents=True, exist_ok=True)
    # The plant's state cannot be saved (JSBSim's is not exposed), so no FMU-state capabilities.
    path = Path(FmuBuilder.build_FMU(HERE / "jsbsim_plant.py", dest=out / "JsbsimPlant.fmu",
                                     canGetAndSetFMUstate=False, canSerializeFMUstate=False))
    _complete_description(path)
    return path


def _complete_description(path: Path) -> None:
    """What PythonFMU 0.7 leaves out of modelDescription.xml: the outputs as InitialUnknowns
    (they are calculated at fmi2ExitInitializationMode; fmpy's validation requires them) and the
    units of the Real variables (from the "(unit)" of each description)."""
    with zipfile.ZipFile(path) as z:
        entries = {name: z.read(name) for name in z.namelist()}
    xml = entries["modelDescription.xml"].decode("utf-8")
    units = set()

    def with_unit(match):
        head, description, body = match.group(1), match.group(2), match.group(3)
        unit = re.search(r"\((m/s|m|rad|Hz)\b", description)
        if unit and "<Real" in body:
            units.add(unit.group(1))
            body = body.replace("<Real", f'<Real unit="{unit.group(1)}"', 1)
        return head + description + body

    xml = re.sub(r'(<ScalarVariable[^>]*description=")([^"]*)("[^>]*>\s*<Real)', with_unit, xml)
    definitions = "".join(f'<Unit name="{u}"/>' for u in sorted(units))
    xml = xml.replace("<LogCategories>", f"<UnitDefinitions>{definitions}</UnitDefinitions>\n\t<LogCategories>", 1)
    outputs = re.search(r"<Outputs>(.*?)</Outputs>", xml, re.S)
    if outputs:
        xml = xml.replace("</Outputs>", f"</Outputs>\n\t\t<InitialUnknowns>{outputs.group(1)}</InitialUnknowns>", 1)
    entries["modelDescription.xml"] = xml.encode("utf-8")
    with zipfile.ZipFile(path, "w", zipfile.ZIP_DEFLATED) as z:
        for name, data in entries.items():
            z.writestr(name, data)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--out", default=str(Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target")) / "fmu"),
                        help="folder to write JsbsimPlant.fmu into (default target/fmu)")
    args = parser.parse_args(argv)
    try:
        import jsbsim  # noqa: F401 - the FMU needs it at run time; say so now, not at instantiation
    except ImportError:
        print("build.py: the jsbsim package is missing (run scripts/python-env.sh)", file=sys.stderr)
        return 1
    print(f"wrote {build(Path(args.out))}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
