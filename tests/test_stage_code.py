"""stage_code: the hash of a stage's library code changes with the code the stage runs, and
only with it. Checked on a small package written here and on a copy of this one."""

from __future__ import annotations

import shutil
from pathlib import Path
from textwrap import dedent

import pytest

from poiseuille_control import stage_code as sc

PACKAGE = Path(sc.__file__).parent

TOY = {
    "__init__.py": "",
    "pipeline.py": """
        from .a import f
        from .c import unused
        from . import sub

        LIMIT = 3


        def helper():
            return f()


        def stage_one():
            return helper()


        def stage_two():
            from .b import g
            return g()


        def stage_three():
            return LIMIT


        TABLE = {}
        for key in ("a", "b"):
            TABLE[key] = len(key)


        def stage_table():
            return TABLE
        """,
    "a.py": "from .d import h\n\ndef f():\n    return h()\n",
    "b.py": "def g():\n    return 2\n",
    "c.py": "def unused():\n    return 3\n",
    "d.py": "def h():\n    return 4\n",
    "sub/__init__.py": """
        from importlib import import_module


        def dynamic_stage(name):
            return import_module(f"{__name__}.{name}").run()
        """,
    "sub/x.py": "def run():\n    return 5\n",
}
STAGES = ("stage_one", "stage_two", "stage_three", "stage_table", "sub.dynamic_stage")


@pytest.fixture
def package(tmp_path, monkeypatch):
    """Point stage_code at a package folder (fresh caches before and after)."""
    def use(root: Path) -> Path:
        monkeypatch.setattr(sc, "ROOT", root)
        clear()
        return root

    def clear():
        for function in (sc._source, sc._module_imports, sc._closure, sc._parsed,
                         sc.stage_code):
            function.cache_clear()

    yield use
    clear()


def toy(root: Path) -> Path:
    for name, text in TOY.items():
        (root / name).parent.mkdir(parents=True, exist_ok=True)
        (root / name).write_text(dedent(text).lstrip())
    return root


def codes(stages=STAGES) -> dict[str, str]:
    return {stage: sc.stage_code(stage) for stage in stages}


def changed_by(package, root: Path, module: str, edit, stages=STAGES) -> set[str]:
    """The stages whose hash an edit of ``module`` (a path in ``root``) changes."""
    package(root)
    before = codes(stages)
    path = root / module
    path.write_text(edit(path.read_text()))
    package(root)
    after = codes(stages)
    return {stage for stage in stages if before[stage] != after[stage]}


@pytest.mark.parametrize("module, edit, expected", [
    # a module imported by what the stage calls, two imports away
    ("d.py", lambda t: t.replace("4", "40"), {"stage_one"}),
    # a module imported inside the stage function, when it runs
    ("b.py", lambda t: t.replace("2", "20"), {"stage_two"}),
    # imported by the stage's module, but used by no stage
    ("c.py", lambda t: t.replace("3", "30"), set()),
    # the stage module itself: only the stages that use the edited name
    ("pipeline.py", lambda t: t.replace("LIMIT = 3", "LIMIT = 30"), {"stage_three"}),
    ("pipeline.py", lambda t: t.replace("return f()", "return 2 * f()"), {"stage_one"}),
    ("pipeline.py", lambda t: t + "\n\ndef stage_four():\n    return 6\n", set()),
    # a registry filled by a loop at module level
    ("pipeline.py", lambda t: t.replace('("a", "b")', '("a", "b", "c")'), {"stage_table"}),
    # a module found only by name at run time: the whole subpackage counts
    ("sub/x.py", lambda t: t.replace("5", "50"), {"sub.dynamic_stage"}),
    # every module runs the package's __init__ first
    ("__init__.py", lambda t: t + "VERSION = 2\n", set(STAGES)),
])
def test_an_edit_changes_the_hash_of_the_stages_that_run_it(package, tmp_path, module, edit,
                                                            expected):
    assert changed_by(package, toy(tmp_path), module, edit) == expected


def test_the_hash_reads_the_text_and_nothing_else(package, tmp_path):
    """The same text in another folder gives the same hash (copies and clones agree)."""
    package(toy(tmp_path / "one"))
    first = codes()
    package(toy(tmp_path / "two"))
    assert codes() == first


def test_an_unknown_stage_is_refused_naming_it(package, tmp_path):
    package(toy(tmp_path))
    with pytest.raises(ValueError, match="no function stage_nine"):
        sc.stage_code("stage_nine")
    with pytest.raises(ValueError, match="stage nowhere.stage_one: no module"):
        sc.stage_code("nowhere.stage_one")


def test_every_stage_of_the_workflow_has_a_hash():
    """The rule files compute these at every start: a stage that is renamed in the library
    but not in its rule fails here, not in the middle of a run."""
    import re

    stages = {m for f in (PACKAGE.parents[1] / "workflow/rules").glob("*.smk")
              for m in re.findall(r'code=stage_code\("([^"]+)"\)', f.read_text())}
    assert len(stages) > 30
    assert all(re.fullmatch(r"[0-9a-f]{16}", sc.stage_code(s)) for s in stages)


# (module edited, stages whose result it can change, stages it cannot)
REAL_EDITS = [
    ("bounds.py", {"open_loop_bound_stage", "closed_loop_bound_stage", "lqe_stage"},
     {"model_stage", "lqr_stage", "table1_stage", "cfd_stages.cfd_stage"}),
    ("tables.py", {"table1_stage", "table2_stage"},
     {"model_stage", "lqr_stage", "open_loop_bound_stage", "cfd_stages.cfd_stage"}),
    ("cfd/solver.py", {"cfd_stages.cfd_stage", "plots.figure_stage"},
     {"model_stage", "lqr_stage", "lqe_stage", "table1_stage"}),
    ("chebyshev.py", {"model_stage", "lqr_stage", "cfd_stages.cfd_stage"}, {"summary_stage"}),
]


@pytest.mark.parametrize("module, reruns, keeps", REAL_EDITS)
def test_an_edit_of_this_package_reruns_what_uses_it(package, tmp_path, module, reruns,
                                                     keeps):
    root = tmp_path / "poiseuille_control"
    shutil.copytree(PACKAGE, root, ignore=shutil.ignore_patterns("__pycache__"))
    stages = reruns | keeps
    changed = changed_by(package, root, module, lambda t: t + "\nEDITED = True\n", stages)
    assert changed == reruns
