"""Build step of the wheel: the Modelica library ``modelica/CableRobots`` (which OMEdit users
open from the checkout) goes into the wheel as package data ``cablerobots/modelica/CableRobots``.
Everything else is declared in pyproject.toml."""

from pathlib import Path

from setuptools import setup
from setuptools.command.build_py import build_py

LIBRARY = Path("modelica") / "CableRobots"


class build_py_with_library(build_py):  # noqa: N801 - setuptools command naming
    def run(self) -> None:
        super().run()
        if getattr(self, "editable_mode", False):  # an editable install reads the checkout's library
            return
        target = Path(self.build_lib) / "cablerobots" / "modelica" / "CableRobots"
        for source in sorted(LIBRARY.rglob("*")):
            if source.is_file() and "__pycache__" not in source.parts:
                destination = target / source.relative_to(LIBRARY)
                self.mkpath(str(destination.parent))
                self.copy_file(str(source), str(destination))


setup(cmdclass={"build_py": build_py_with_library})
