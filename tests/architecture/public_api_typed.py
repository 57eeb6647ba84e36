"""The public API as a user's program calls it: checked by mypy (tests/architecture/
test_types.py), never run. Each line is a use the annotations must allow."""

from pathlib import Path

import trimesh

from gielis.aesthetics import DEFAULT
from gielis.aesthetics.registry import Measure, get, measures
from gielis.aesthetics.scoring import Scores, score
from gielis.filescore.outputs import read_results
from gielis.filescore.record import FileResult
from gielis.render import ViewSet, get_renderer
from gielis.shapes.presets import preset
from gielis.shapes.spaces import ParameterSpace, genome_key, space
from gielis.shapes.supershape import Supershape

shape: Supershape = preset("star")
mesh: trimesh.Trimesh = shape.mesh(64)
views: ViewSet = get_renderer(128, "fibonacci-64").render(mesh)
scores: Scores = score(mesh, views=views, genome=shape.genome)
complexity: float = scores["view_complexity"]
names: tuple[str, ...] = tuple(DEFAULT)
every: dict[str, Measure] = measures()
direction: str = get("view_complexity").direction
sp: ParameterSpace = space("0-60")
key: str = genome_key(shape.genome)
results: list[FileResult] = read_results(Path("scores.json"))
