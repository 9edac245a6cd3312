"""Bad input: each kind of wrong YAML gets one clear line naming the key, and exit code 2."""

import subprocess
import sys

import pytest

from mjlander import config
from mjlander.app import cli


def write(tmp_path, text):
    p = tmp_path / "bad.yaml"
    p.write_text(text)
    return p


CASES = [
    ("reference: {kind: hover\n  center: [0, 0", "malformed YAML"),
    ("vehicle: {mas: 100}", "vehicle.mas: unknown key"),
    ("vehicle: {mass: heavy}", "vehicle.mass [kg]: expected a number, got 'heavy'"),
    ("vehicle: {mass: -5}", "vehicle.mass [kg]: must be > 0, got -5.0"),
    ("sensors: {translation_cutoff: 0}", "sensors.translation_cutoff [rad/s]: must be > 0, got 0.0"),
    ("sensors: {rotation_cutoff: -3}", "sensors.rotation_cutoff [rad/s]: must be > 0, got -3.0"),
    ("wind: {max: .nan}", "wind.max [m/s]: must be finite, got nan"),
    ("vehicle: {inertia: [0.1, 0.1]}", "vehicle.inertia [kg m^2]: expected 3 elements"),
    ("simulation: {timestep: 0.001, control_period: 0.0025}",
     "simulation.control_period [s]: must be a whole number of physics steps"),
    ("wind: {min: 30, max: 20}", "wind.min [m/s]: must be <= wind.max"),
    ("controller: {mixer: magic}", "controller.mixer: must be one of clip, desaturate, ideal"),
    ("wind: {enabled: yes please}", "wind.enabled: expected true or false"),
    ("controller: {gains: {z: {kp: 1, kx: 2}}}", "controller.gains.z.kx: unknown key"),
    ("- just\n- a list", "scenario: expected a mapping"),
]


@pytest.mark.parametrize("text,message", CASES)
def test_bad_yaml_raises_config_error_naming_the_key(tmp_path, text, message):
    with pytest.raises(config.ConfigError) as e:
        config.load_scenario(write(tmp_path, text))
    assert message in str(e.value)
    assert "\n" not in str(e.value)


@pytest.mark.parametrize("text,message", CASES[:4])
def test_cli_reports_bad_input_in_one_line_with_exit_code_2(tmp_path, capsys, text, message):
    rc = cli.main(["run", str(write(tmp_path, text))])
    assert rc == 2
    err = capsys.readouterr().err
    assert message in err
    assert err.count("\n") == 1 and "Traceback" not in err


def test_cli_subprocess_has_no_traceback(tmp_path):
    p = write(tmp_path, "vehicle: {mass: -1}")
    r = subprocess.run([sys.executable, "-m", "mjlander.app.cli", "run", str(p)],
                       capture_output=True, text=True)
    assert r.returncode == 2
    assert r.stderr.strip() == "mjlander: error: vehicle.mass [kg]: must be > 0, got -1.0"


def test_cli_bad_set_override_names_key(tmp_path, capsys, scenario_dir):
    rc = cli.main(["run", str(scenario_dir / "hover.yaml"), "--set", "sensors.rotation_cutoff=0"])
    assert rc == 2
    assert "sensors.rotation_cutoff [rad/s]: must be > 0" in capsys.readouterr().err


def test_every_shipped_scenario_loads(scenario_dir):
    for p in sorted(scenario_dir.glob("*.yaml")):
        config.load_scenario(p)


def test_resolved_config_round_trips(scenario_dir):
    import yaml

    sc = config.load_scenario(scenario_dir / "lissajous_wind.yaml")
    again = config.from_dict(config.Scenario, yaml.safe_load(config.dump_yaml(sc)))
    assert again == sc
