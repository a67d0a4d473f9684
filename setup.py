"""What the wheel holds: the animeditor packages, and the top-level resources/ folder as animeditor/resources.

The metadata is in pyproject.toml. resources/ stays where the project's layout puts it (beside the
package in a checkout, read from there by an editable install); in a wheel it lives inside the
package, so a plain ``pip install .`` works. ``animeditor.resource_files`` finds it in either place
through importlib.resources.
"""

from setuptools import find_packages, setup

setup(
    packages=find_packages(include=["animeditor", "animeditor.*"]) + ["animeditor.resources"],
    package_dir={"animeditor.resources": "resources"},
    package_data={"animeditor": ["py.typed"], "animeditor.resources": ["schema/*.json", "shaders/*"]},
)
