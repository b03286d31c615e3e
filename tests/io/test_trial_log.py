"""A sea-trial log's record (``LOG.json`` beside ``LOG.csv``): the model it names is the default
of ``identify --log`` and ``estimate``, and a model smaller than a log's is warned of."""

from __future__ import annotations

from pathlib import Path

import pytest

from rbk_sym.io.trial_log import log_record, logs_model, record_path


def _log(d: Path, name: str, record: str | None) -> str:
    p = d / f"{name}.csv"
    p.write_text("t\n0\n")
    if record is not None:
        record_path(p).write_text(record)
    return str(p)


def test_the_record_names_the_model(tmp_path: Path) -> None:
    six, none = _log(tmp_path, "a", '{"dofs": "6dof"}'), _log(tmp_path, "b", None)
    assert log_record(none) is None and log_record(six) == {"dofs": "6dof"}
    assert logs_model([six, none], None, "3dof") == ("6dof", [])
    assert logs_model([none], None, "3dof") == ("3dof", [])
    dofs, warn = logs_model([six], "3dof", "3dof")
    assert dofs == "3dof" and len(warn) == 1
    assert "was made by the 6dof model; the 3dof model lacks 3 of its DOFs" in warn[0]
    assert logs_model([six], "6dof", "3dof") == ("6dof", [])


@pytest.mark.parametrize(
    ("records", "says"),
    [(['{"dofs": "6dof"}', '{"dofs": "3dof"}'], "the logs were made by different models (3dof, 6dof); give --dofs"),
     (["{not json"], "a.json: not valid JSON"), (["[1, 2]"], "a.json: must be a JSON object"),
     (['{"dofs": "7dof"}'], "a.json: dofs: must be one of")],
)  # fmt: skip
def test_a_bad_or_conflicting_record_is_one_line(records: list[str], says: str, tmp_path: Path) -> None:  # fmt: skip
    paths = [_log(tmp_path, n, r) for n, r in zip("ab", records, strict=False)]
    with pytest.raises(ValueError, match=None) as e:
        logs_model(paths, None, "3dof")
    assert says in str(e.value) and "\n" not in str(e.value)
