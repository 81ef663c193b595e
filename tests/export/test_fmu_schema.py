"""The library's FMUs against the FMI 2.0 XML schema fmpy ships, fmpy's own validator, and the
model description attributes importers show: the library version and the generation tool."""

from __future__ import annotations

import re
import zipfile
from pathlib import Path

import fmpy
import pytest
from fmpy.validation import validate_fmu as fmpy_validate_fmu
from lxml import etree

import cablerobots
from cablerobots.export import ensure_fmu
from cablerobots.export.description import library_version
from cablerobots.library import default_library, example_models
from cablerobots.studies import cablar
from tests.support.cli import export_source
from tests.support.fmi_validation import validate_fmu
from tests.support.library_fmus import fmu_dir

SCHEMA = Path(fmpy.__file__).parent / "schema" / "fmi2" / "fmi2ModelDescription.xsd"
LIBRARY_MODELS = [*example_models(), "CableRobots.Robots.CABLAR"]


@pytest.fixture(scope="module")
def schema() -> etree.XMLSchema:
    return etree.XMLSchema(etree.parse(str(SCHEMA)))


@pytest.fixture(scope="module", params=LIBRARY_MODELS)
def library_fmu(request) -> Path:
    if request.param == "CableRobots.Robots.CABLAR":
        return cablar.cablar_fmu(fmu_dir=fmu_dir(), backend="builtin")
    return ensure_fmu(default_library(), request.param, fmu_dir(), backend="builtin")


def _description(fmu: Path) -> etree._Element:
    with zipfile.ZipFile(fmu) as archive:
        return etree.fromstring(archive.read("modelDescription.xml"))


def test_library_fmu_model_description_follows_the_fmi2_schema(library_fmu, schema):
    root = _description(library_fmu)
    assert schema.validate(root), [str(e) for e in schema.error_log]


def test_library_fmu_passes_fmpy_validate(library_fmu):
    assert validate_fmu(str(library_fmu)) == []


def test_library_fmu_carries_library_version_and_generation_tool(library_fmu):
    root = _description(library_fmu)
    assert root.get("version") == library_version(default_library(), "CableRobots.Robots.CABLAR") == "0.1.0"
    tool = root.get("generationTool")
    assert tool.startswith(f"CableRobots {cablerobots.__version__} builtin exporter")


def test_library_version_is_read_from_the_top_package(tmp_path):
    single = tmp_path / "Lib.mo"
    single.write_text('package Lib\n  model M\n  end M;\n  annotation(version = "2.3.1", uses(X(version = "9")));\n'
                      'end Lib;\n')
    assert library_version(single, "Lib.M") == "2.3.1"  # not the version of a library it uses
    folder = tmp_path / "Pkg"
    folder.mkdir()
    (folder / "package.mo").write_text('package Pkg\n  annotation(version="1.0.0-beta.2");\nend Pkg;\n')
    assert library_version(folder, "Pkg.Sub.Model") == "1.0.0-beta.2"
    (tmp_path / "Bare.mo").write_text("model Bare\nend Bare;\n")
    assert library_version(tmp_path / "Bare.mo", "Bare") is None


def test_schema_check_catches_a_broken_description(schema):
    """The schema check can fail: an Unknown without its index is refused."""
    broken = etree.fromstring(
        b'<fmiModelDescription fmiVersion="2.0" modelName="m" guid="{0}"><ModelVariables/>'
        b'<ModelStructure><Outputs><Unknown dependencies="1"/></Outputs></ModelStructure></fmiModelDescription>')
    assert not schema.validate(broken)


ARRAYS = """model Arrays
  parameter Real k[3] = {1, 2, 3};
  Real x[3, 2](each start = 1, each fixed = true);
equation
  for i in 1:3 loop
    der(x[i, 1]) = -k[i]*x[i, 1];
    der(x[i, 2]) = -k[i]*x[i, 2] + x[i, 1];
  end for;
end Arrays;
"""


def test_the_validator_run_per_name_shape_finds_what_fmpys_finds(tmp_path):
    """tests.support.fmi_validation checks one name of each shape with fmpy's grammar: a name
    made illegal (a part starting with a digit) among the indexed ones is still found, as fmpy's
    own validate_fmu finds it, and the untouched FMU is valid for both (a small model of arrays:
    fmpy's check takes ~35 ms a name)."""
    fmu = export_source(tmp_path, "Arrays", ARRAYS)
    assert validate_fmu(fmu) == [] == fmpy_validate_fmu(str(fmu))
    broken = tmp_path / "broken" / fmu.name
    broken.parent.mkdir()
    with zipfile.ZipFile(fmu) as source, zipfile.ZipFile(broken, "w") as target:
        for item in source.infolist():
            data = source.read(item)
            if item.filename == "modelDescription.xml":
                text = data.decode("utf-8")
                indexed = re.search(r'name="([^"]*\[[0-9]+\][^"]*)"', text).group(1)
                text = text.replace(f'name="{indexed}"', f'name="{indexed}.2nd"', 1)
                data = text.encode("utf-8")
            target.writestr(item, data)
    ours, fmpys = validate_fmu(broken), fmpy_validate_fmu(str(broken))
    assert len(ours) == 1 and f"{indexed}.2nd" in ours[0]
    assert len(fmpys) == 1 and f"{indexed}.2nd" in fmpys[0]
