"""test_design.py: designs from Python: keys read and written by their dotted names, files
written and read back bit for bit, and every refusal with the message `sabot` prints for the
same mistake (a design file's, or an objective file's `fixed:` setting, which sets a design
key by its dotted name as Design does)."""

import os
import re

import pytest

import sabot
from conftest import SOURCE, cli, design_path


def test_load_reads_the_files_numbers_in_file_units():
    d = sabot.Design.load(design_path("lift-hole"))
    assert d.name == "lift-hole"
    assert d["geometry.scoop.position_mm"] == 12.0
    assert d["geometry.cavity.start_mm"] == 22.2
    assert d["run.mode"] == "cg"
    assert d["geometry.cavity.pressurised"] is True
    assert d["model.gap_threshold_mm"] == "auto"
    assert "flight.mach" in d.keys()


def test_set_changes_the_run_as_the_file_would(tmp_path):
    d = sabot.Design.load(design_path("lift-hole"))
    d["geometry.scoop.position_mm"] = 10
    d["run.mode"] = "contact"
    assert d["geometry.scoop.position_mm"] == 10.0 and d["run.mode"] == "contact"
    # the same change made in the file gives the same metrics bit for bit
    text = open(design_path("lift-hole")).read()
    text = text.replace("position_mm: 12 ", "position_mm: 10 ").replace("  mode: cg ",
                                                                        "  mode: contact ")
    f = tmp_path / "edited.yaml"
    f.write_text(text)
    a, b = sabot.run(d), sabot.run(f)
    assert {k: v.hex() for k, v in a.metrics.items()} == {k: v.hex() for k, v in b.metrics.items()}


def test_write_reads_back_bit_for_bit(tmp_path):
    for name in ("conventional", "lift", "lift-hole", "hvp016"):
        d = sabot.Design.load(design_path(name))
        d["flight.T_inf_K"] = 288.1 + 0.2 / 3  # not a short decimal
        d.write(tmp_path / (name + ".yaml"))
        e = sabot.Design.load(tmp_path / (name + ".yaml"))
        for k in d.keys():
            if isinstance(d[k], float):
                assert d[k].hex() == e[k].hex(), k
            elif k != "name":
                assert d[k] == e[k], k


def test_a_refused_change_leaves_the_design_as_it_was():
    d = sabot.Design.load(design_path("lift-hole"))
    before = d.text()
    with pytest.raises(sabot.InputError):
        d["geometry.scoop.position_mm"] = 14  # the scoop's foot passes the cavity's start
    assert d.text() == before
    # the two together are valid: update checks once
    d.update({"geometry.scoop.position_mm": 14, "geometry.cavity.start_mm": 26.2})
    assert d["geometry.scoop.position_mm"] == 14.0


def _file_with(tmp_path, name, old, new):
    text = open(design_path("lift-hole")).read()
    assert re.search(old, text, re.M)
    f = tmp_path / name
    f.write_text(re.sub(old, new, text, count=1, flags=re.M))
    return str(f)


@pytest.mark.parametrize("name,old,new", [
    ("badval.yaml", r"^  mach: .*$", "  mach: 1.0e6"),
    ("badkey.yaml", r"^  mach: (.*)$", r"  mach: \1\n  bogus: 3"),
    ("badenum.yaml", r"^  mode: .*$", "  mode: contakt"),
    ("badtext.yaml", r"^  mach: .*$", "  mach: three"),
    ("badyaml.yaml", r"^  mach: .*$", "  mach: [3,"),
])
def test_a_bad_file_raises_the_clis_message(tmp_path, name, old, new):
    path = _file_with(tmp_path, name, old, new)
    rc, out, err = cli("run", path, check=False)
    assert rc == 2
    with pytest.raises(sabot.InputError) as e:
        sabot.Design.load(path)
    assert e.value.message == err.strip()
    assert e.value.status == -1


def test_a_missing_file_raises_the_clis_message(tmp_path):
    path = str(tmp_path / "missing.yaml")
    rc, out, err = cli("run", path, check=False)
    with pytest.raises(sabot.InputError) as e:
        sabot.Design.load(path)
    assert rc == 2 and str(e.value) == err.strip()


def test_a_bad_key_raises_the_message_of_the_key_in_a_file(tmp_path):
    path = _file_with(tmp_path, "badkey.yaml", r"^  mach: (.*)$", r"  mach: \1\n  bogus: 3")
    _, _, err = cli("run", path, check=False)
    # "FILE:LINE:COL: error: flight.bogus: unknown key 'bogus' (allowed: mach, ...)"
    cli_msg = err.strip().split(": error: ", 1)[1]
    d = sabot.Design.load(design_path("lift-hole"))
    with pytest.raises(sabot.InputError) as e:
        d["flight.bogus"] = 3
    assert str(e.value) == "%s: error: %s" % (d.source, cli_msg)


def _fixed_message(tmp_path, setting):
    """`sabot optimize` on balanced.yaml with one `fixed:` setting: its message."""
    text = open(os.path.join(SOURCE, "objectives", "balanced.yaml")).read()
    text = text.replace("base_design: ../designs/lift-hole.yaml",
                        "base_design: %s" % design_path("lift-hole"))
    text = text.replace("# fixed:\n", "fixed:\n  %s\n" % setting, 1)
    f = tmp_path / "obj.yaml"
    f.write_text(text)
    rc, out, err = cli("optimize", f, "--out", tmp_path / "out", check=False)
    assert rc == 2
    return err.strip()


@pytest.mark.parametrize("key,value,setting,after", [
    ("run.mode", "contakt", "run.mode: contakt", "error: fixed: "),
    ("flight.mach", "abc", "flight.mach: abc", "error: fixed: "),
    ("flight.mach", 1e6, "flight.mach: 1.0e6", "is invalid: "),
])
def test_a_bad_value_raises_the_clis_message(tmp_path, key, value, setting, after):
    cli_msg = _fixed_message(tmp_path, setting)
    d = sabot.Design.load(design_path("lift-hole"))
    with pytest.raises(sabot.InputError) as e:
        d[key] = value
    tail = cli_msg.split(after, 1)[1]
    if after == "is invalid: ":
        # the CLI's validation names the design by its path as the objective loaded it
        assert str(e.value) == tail.replace(tail.split(": error: ")[0], d.source)
    else:
        assert str(e.value) == "%s: error: %s" % (d.source, tail)


def test_a_design_built_in_code_is_named_in_messages():
    d = sabot.Design()
    assert d.name == "default" and d.source == ""
    with pytest.raises(sabot.InputError, match=r"^design 'default': error: flight.mach: 1e\+06 is "
                       r"out of range \(allowed: \(1, 30\]\)$"):
        d["flight.mach"] = 1e6
    with pytest.raises(sabot.InputError, match="not a key"):
        d["geometry.scoop"] = 1
