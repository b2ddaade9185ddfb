"""The model descriptions kept in the repository (modelDescription/*.xml for FMI 2.0,
modelDescription/fmi3/*.xml for FMI 3.0) are what fmu-build packs, byte for byte, and each one
passes fmpy's validate_fmu (schema, variable names, ModelStructure, start values, units).
tests/interface.rs checks that they match the code; this checks that they match the files."""

from __future__ import annotations

import os
import shutil
import zipfile
from pathlib import Path

import pytest
from fmpy.validation import validate_fmu

ROOT = Path(__file__).resolve().parents[2]
FMU_DIR = Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target")) / "fmu"
KEPT = ROOT / "modelDescription"
# (kept folder, folder of the packed files, fmiVersion)
VERSIONS = [(KEPT, FMU_DIR, "2.0"), (KEPT / "fmi3", FMU_DIR / "fmi3", "3.0")]


@pytest.mark.parametrize("kept_dir, fmu_dir, version", VERSIONS, ids=["fmi2", "fmi3"])
def test_the_packed_descriptions_are_the_kept_ones(built_fmus, kept_dir, fmu_dir, version):
    kept = sorted(p.stem for p in kept_dir.glob("*.xml"))
    # JsbsimPlant.fmu is PythonFMU's (fmus/jsbsim-plant): its description is generated at each
    # build (GUID, date) and tested by test_jsbsim_plant.py, so none is kept.
    packed = sorted(p.stem for p in fmu_dir.glob("*.fmu") if p.stem != "JsbsimPlant")
    assert kept == packed, f"kept {kept} but fmu-build wrote {packed}"
    for name in kept:
        with zipfile.ZipFile(fmu_dir / f"{name}.fmu") as z:
            inside = z.read("modelDescription.xml")
        text = (kept_dir / f"{name}.xml").read_bytes()
        assert inside == text, f"{fmu_dir / name}.fmu packs another description than {kept_dir / name}.xml"
        assert f'fmiVersion="{version}"'.encode() in text, name


@pytest.mark.parametrize("kept_dir, fmu_dir, version", VERSIONS, ids=["fmi2", "fmi3"])
def test_every_kept_description_validates(tmp_path, kept_dir, fmu_dir, version):
    files = sorted(kept_dir.glob("*.xml"))
    assert len(files) == 4, files
    for xml in files:
        # validate_fmu reads an extracted FMU: a folder with modelDescription.xml.
        folder = tmp_path / version / xml.stem
        folder.mkdir(parents=True)
        shutil.copyfile(xml, folder / "modelDescription.xml")
        assert validate_fmu(str(folder)) == [], xml
