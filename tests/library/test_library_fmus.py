"""Every example of the Modelica library exports to a valid FMU that matches its reference."""

from __future__ import annotations

import re

import pytest
from fmpy import read_model_description

from cablerobots.export import ensure_fmu
from cablerobots.library import default_library, example_models
from cablerobots.studies import regress
from tests.support.fmi_validation import validate_fmu
from tests.support.library_fmus import backend, fmu_dir

EXAMPLES = example_models()


@pytest.fixture(scope="module", params=EXAMPLES)
def example(request):
    return request.param, ensure_fmu(default_library(), request.param, fmu_dir(), backend=backend())


def test_example_fmu_is_valid_fmi2(example):
    model, fmu = example
    assert validate_fmu(str(fmu)) == []
    md = read_model_description(str(fmu), validate=True)
    assert md.modelName == model
    assert md.modelExchange is not None and md.coSimulation is not None
    assert md.defaultExperiment is not None and float(md.defaultExperiment.stopTime) > 0
    assert any(v.causality == "output" for v in md.modelVariables)


def test_example_source_has_experiment_and_documentation(example):
    model, _ = example
    text = (default_library() / "Examples" / f"{model.split('.')[-1]}.mo").read_text()
    assert re.search(r"annotation\(experiment\(StopTime", text)
    assert "Documentation(info" in text


def test_example_matches_its_reference(example, tmp_path):
    model, _ = example
    report = regress.run(models=[model], out=tmp_path, fmu_dir=fmu_dir(), backend=backend())
    assert report.passed, report.table[~report.table["passed"]]


def test_every_library_class_file_is_listed_in_its_package_order():
    """MSL layout: one class per file, package.mo and package.order in each folder."""
    root = default_library()
    packages = [p for p in root.rglob("*") if p.is_dir() and "Resources" not in p.relative_to(root).parts]
    for folder in [root, *packages]:  # Resources/ (reference results) holds no classes, as in the MSL
        order = (folder / "package.order").read_text().split()
        classes = sorted(p.stem for p in folder.glob("*.mo") if p.name != "package.mo")
        classes += sorted(p.name for p in folder.iterdir() if p.is_dir() and p.name != "Resources")
        assert sorted(order) == sorted(classes), folder
        assert (folder / "package.mo").is_file()
