"""rmpkit.load: configurations, overrides, seeds, and every configuration error as rmpkit.ConfigError with the CLI's
exact text and its diagnostics."""

import shlex
from pathlib import Path

import numpy as np
import pytest

import rmpkit
from conftest import source


def test_load_gives_the_configuration(panda_reach):
    cfg = rmpkit.load(panda_reach)
    assert isinstance(cfg, rmpkit.Configuration)
    assert cfg.file == panda_reach
    assert cfg.robot.name == "panda" and cfg.robot.nq == 7 and cfg.robot.nv == 7
    assert cfg.q0.shape == (7,) and cfg.q0.dtype == np.float64
    assert cfg.configuration_names == cfg.robot.configuration_names
    paths = [node["path"] for node in cfg.tree.nodes]
    assert paths[0] == "/tree" and "/tree/hand/reach" in paths
    assert cfg.tree.node("hand/reach")["type"] == "rmp/spring_damper"
    assert cfg.adapter_id is None and cfg.input_id is None
    assert cfg.simulation["dt"] == cfg.dt > 0


def test_overrides_as_a_dict_or_as_strings_and_the_seed(panda_reach):
    by_dict = rmpkit.load(panda_reach, set={"simulation.duration": 0.25, "tree.hand.reach.params.k_p": 40}, seed=7)
    by_list = rmpkit.load(panda_reach, set=["simulation.duration=0.25", "tree.hand.reach.params.k_p=40"], seed=7)
    for cfg in (by_dict, by_list):
        assert cfg.simulation["duration"] == 0.25
        assert cfg.seed == 7
    assert rmpkit.load(panda_reach, set="simulation.dt=0.004").dt == 0.004
    vector = rmpkit.load(panda_reach, set={"robot.q0": np.zeros(7)})
    assert np.array_equal(vector.q0, np.zeros(7))


def test_a_bad_override_is_a_config_error_located_at_the_override(panda_reach):
    with pytest.raises(rmpkit.ConfigError) as caught:
        rmpkit.load(panda_reach, set={"tree.hand.reach.params.k_p": -1})
    diagnostic, = caught.value.diagnostics
    assert diagnostic.location.startswith("--set tree.hand.reach.params.k_p=-1")
    assert diagnostic.file is None and diagnostic.line is None
    assert "k_p" in diagnostic.message
    with pytest.raises(TypeError, match="cannot write a object as a YAML value"):
        rmpkit.load(panda_reach, set={"simulation.duration": object()})
    with pytest.raises(ValueError, match="seed must be a non-negative integer"):
        rmpkit.load(panda_reach, seed=-1)


def test_a_missing_file_is_a_config_error():
    with pytest.raises(rmpkit.ConfigError) as caught:
        rmpkit.load("/no/such.yaml")
    assert str(caught.value) == "/no/such.yaml: error: cannot read the configuration: the file does not exist"
    assert isinstance(caught.value, rmpkit.Error) and isinstance(caught.value, RuntimeError)


def test_load_string_resolves_paths_against_its_base_dir():
    text = Path(source("configs/examples/panda_reach.yaml")).read_text()
    cfg = rmpkit.load_string(text, base_dir=source("configs/examples"), source_name="inline.yaml")
    assert cfg.robot.name == "panda"
    with pytest.raises(rmpkit.ConfigError) as caught:
        rmpkit.load_string("tree: {a: {type: rmp/dampin}}\nspace: {dim: 2}\nsimulation: {duration: 1, dt: 0.01}\n",
                           source_name="inline.yaml")
    assert str(caught.value) == ("inline.yaml:1:18: error: /tree/a: unknown plugin id 'rmp/dampin'\n"
                                 "  note: did you mean 'rmp/damping'?\n"
                                 "  note: 'rmpkit plugins' lists the leaf policies and task maps found\n"
                                 "  note: 'rmp/dampin' may come from a library that is not on the configuration's "
                                 "'plugins:' list or on RMPKIT_PLUGIN_PATH (':'-separated directories): add its file "
                                 "or folder to either\n"
                                 "  note: searched: rmpkit's plugin folder (rmpkit/plugins beside librmpkit); "
                                 "RMPKIT_PLUGIN_PATH: not set; no 'plugins:' list")
    assert caught.value.diagnostics[0].notes[0] == "did you mean 'rmp/damping'?"


def bad_configs():
    folder = Path(source("tests/bad_configs"))
    return sorted(folder.glob("*.yaml"))


def overrides_and_seed(args_file: Path):
    """The --set and --seed arguments of a NAME.args file."""
    words = shlex.split(args_file.read_text()) if args_file.exists() else []
    overrides, seed = [], None
    i = 0
    while i < len(words):
        if words[i] == "--set":
            overrides.append(words[i + 1])
            i += 2
        elif words[i].startswith("--set="):
            overrides.append(words[i][6:])
            i += 1
        elif words[i] == "--seed":
            seed = int(words[i + 1])
            i += 2
        else:
            raise AssertionError(f"{args_file}: unexpected argument {words[i]!r}")
    return overrides, seed


def test_every_broken_configuration_raises_the_clis_exact_messages(monkeypatch):
    """tests/bad_configs: the corpus `rmpkit check` is tested on (exact stderr in NAME.expected), from Python."""
    files = bad_configs()
    assert len(files) >= 100
    monkeypatch.chdir(files[0].parent)
    for file in files:
        overrides, seed = overrides_and_seed(file.with_suffix(".args"))
        with pytest.raises(rmpkit.ConfigError) as caught:
            rmpkit.load(file.name, set=overrides, seed=seed)
        error = caught.value
        count = len(error.diagnostics)
        printed = "".join(d.format() + "\n" for d in error.diagnostics) + f"{count} error{'' if count == 1 else 's'}\n"
        assert printed == file.with_suffix(".expected").read_text(), file.name
        assert str(error) == "\n".join(d.format() for d in error.diagnostics), file.name


def test_diagnostics_carry_location_path_plugin_message_and_notes(monkeypatch):
    monkeypatch.chdir(source("tests/bad_configs"))
    with pytest.raises(rmpkit.ConfigError) as caught:
        rmpkit.load("03_unknown_robot_key.yaml")
    diagnostic, = caught.value.diagnostics
    assert diagnostic.location == "03_unknown_robot_key.yaml:3:3"
    assert (diagnostic.file, diagnostic.line, diagnostic.column) == ("03_unknown_robot_key.yaml", 3, 3)
    assert diagnostic.path == "/robot" and diagnostic.plugin == ""
    assert diagnostic.message == "unknown key 'base_positon'"
    assert diagnostic.notes == ("did you mean 'base_position'?",
                                "accepted keys: urdf, floating_base, base_position, base_rpy, q0, qd0, collision_bodies, packages")
