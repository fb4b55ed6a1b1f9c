"""A catalogue of bad inputs and faults, tried as a new user would: each ends in one line
on stderr naming what is wrong, exit status 2, no traceback, and an output folder that
held an earlier run left byte for byte as it was.

The catalogue calls `cli.main` in this process (an uncaught exception would fail the
test as a traceback would); the entry point itself, signals and dying workers run as
processes below."""

import contextlib
import io
import os
import signal
import socket
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

from biped_drake import batch, outputs
from biped_drake.cli import main
from child_processes import popen_hearing_ctrl_c

BAD_CONFIGS = {
    "unclosed brace": ("plant: {time_step: 0.0025\n", "not valid YAML"),
    "tab indent": ("contact:\n\tfriction: 1\n", "not valid YAML"),
    "section as a list": ("contact: [1, 2]\n", "contact: expected a mapping"),
    "text for a number": ('contact:\n  friction: "high"\n', "contact.friction: expected a number"),
    "misspelled key": ("durration: 3\n", "unknown field 'durration'"),
    "misspelled nested key": ("hat_controller:\n  rotation_kpp: 3\n", "hat_controller.rotation_kpp"),
    "word for duration": ("duration: soon\n", "duration"),
    "unknown solver": ("plant:\n  discrete_contact_approximation: sapp\n", "discrete_contact_approximation"),
    "unknown contact model": ("plant:\n  contact_model: magic\n", "plant.contact_model"),
    "negative penetration allowance": ("plant:\n  penetration_allowance: -1\n", "plant.penetration_allowance"),
    "infinite time step": ("plant:\n  time_step: .inf\n", "plant.time_step must be finite"),
    "tiny time step": ("plant:\n  time_step: 1.0e-7\n", "plant.time_step must be in"),
    "huge time step": ("plant:\n  time_step: 1.0\n", "plant.time_step must be in"),
    "infinite block level": ("actuation:\n  dofs:\n    knee:\n      flexor: [{start_percent: 0, end_percent: 50, "
                             "level: .inf}]\n", "actuation.dofs.knee.flexor[0].level must be finite"),
    "negative block level": ("actuation:\n  dofs:\n    knee:\n      flexor: [{start_percent: 0, end_percent: 50, "
                             "level: -3}]\n", "level must be >= 0"),
    "block edge past 100 %": ("actuation:\n  dofs:\n    knee:\n      flexor: [{start_percent: 0, end_percent: 150, "
                              "level: 3}]\n", "block edges"),
    "infinite stiffness constant": ("actuation:\n  dofs:\n    knee: {flexor_c: .inf}\n",
                                    "knee.flexor_c must be finite"),
    "negative stiffness constant": ("actuation:\n  dofs:\n    knee: {flexor_c: -1.0}\n", "stiffness constant"),
    "unknown actuated joint": ("actuation:\n  dofs:\n    elbow: {flexor_c: 1.0}\n", "elbow"),
    "tiny period": ("actuation:\n  period: 1.0e-6\n", "actuation.period must be in"),
    "infinite period": ("actuation:\n  period: .inf\n", "actuation.period must be finite"),
    "left offset of a cycle": ("actuation:\n  left_phase_offset: 1.2\n", "left_phase_offset"),
    "infinite damping ratio": ("actuation:\n  damping_ratio: .inf\n", "damping_ratio must be finite"),
    "infinite contact stiffness": ("contact:\n  point_stiffness: .inf\n", "contact.point_stiffness must be finite"),
    "infinite friction": ("contact:\n  friction: .inf\n", "contact.friction must be finite"),
    "zero friction": ("contact:\n  friction: 0\n", "contact.friction must be > 0"),
    "negative slab": ("contact:\n  hydroelastic_slab_thickness: -0.1\n", "hydroelastic_slab_thickness"),
    "unknown compliant side": ("contact:\n  hydroelastic_compliant_side: both\n", "hydroelastic_compliant_side"),
    "unknown passive joint": ("passive:\n  dofs:\n    elbow: {a1: 1, k1: 1, a2: 1, k2: -1}\n", "elbow"),
    "passive k1 negative": ("passive:\n  dofs:\n    knee: {a1: 1, k1: -1, a2: 1, k2: -1}\n", "k1 > 0"),
    "hysteresis of 150 %": ("passive:\n  hysteresis_fraction: 1.5\n", "hysteresis_fraction"),
    "NaN initial angle": ("initial_state:\n  joint_angles: {right_knee: .nan}\n", "right_knee must be finite"),
    "unknown initial joint": ("initial_state:\n  joint_angles: {right_elbow: 0.1}\n", "right_elbow"),
    "initial angle of 10 rad": ("initial_state:\n  joint_angles: {right_knee: 10}\n", "right_knee must be in"),
    "sample rate above the step rate": ("log:\n  sample_rate: 10000\n", "log.sample_rate must be in"),
    "infinite sample rate": ("log:\n  sample_rate: .inf\n", "log.sample_rate must be finite"),
    "duration of 30000 years": ("duration: 1.0e12\n", "duration must be in"),
    "negative HAT tilt": ("fall:\n  max_hat_tilt: -10\n", "fall.max_hat_tilt"),
    "negative HAT gain": ("hat_controller:\n  rotation_kp: -5\n", "hat_controller.rotation_kp"),
    "two reference angles": ("hat_controller:\n  reference_rpy: [0, 0]\n", "reference_rpy needs 3"),
    "push on an unknown body": ("disturbances:\n  - !Push {body: arm, force: [100, 0, 0], start_time: 1}\n",
                                "unknown body 'arm'"),
    "push with no force": ("disturbances:\n  - !Push {body: pelvis, start_time: 1}\n", "a push needs a force"),
    "push with time and event": ("disturbances:\n  - !Push {force: [1, 0, 0], start_time: 1, cycle: 2}\n",
                                 "either start_time"),
    "negative payload": ("disturbances:\n  - !Payload {body: hat, mass: -5}\n", "mass must be > 0"),
    "slope of 45 deg": ("ground: {pitch_deg: 45}\n", "ground.pitch_deg must be within"),
    "unknown disturbance": ("disturbances:\n  - !Shove {force: [1, 0, 0]}\n", "unknown tag '!Shove', not one of"),
    "unknown log output": ("log:\n  outputs: [hat_wrench, foot_forces, torque]\n", "torque"),
    "log without what the metrics read": ("log:\n  outputs: [activation, hat_wrench]\n", "foot_forces"),
    "implicit damping below half": ("numerics:\n  implicit_damping_fraction: 0.3\n", "implicit_damping_fraction"),
    "controller params as a list": ("controller:\n  params: [1, 2]\n", "controller.params"),
    "unknown gym action mode": ("gym:\n  action_mode: torque\n", "gym.action_mode must be one of setpoint, raw"),
    "negative control period": ("gym:\n  control_period: -0.02\n", "gym.control_period must be > 0"),
    "word for a reward weight": ("gym:\n  progress_weight: lots\n", "gym.progress_weight: expected a number"),
    "untagged disturbance": ("disturbances:\n  - {force: [100, 0, 0], start_time: 1}\n", "needs a tag"),
    "python tag in controller params": ("controller:\n  params: {kp: !!python/object/apply:os.system [echo hi]}\n",
                                        "controller.params.kp: unsupported YAML tag"),
    "python tag deep in controller params": ("controller:\n  params: {targets: [[0, !!python/name:os.system ]]}\n",
                                             "unsupported YAML tag"),
    "python tag on a number": ("duration: !!python/float 3\n", "duration: unsupported YAML tag"),
    "a type's tag on a number": ("duration: !Push 3\n", "duration: unsupported YAML tag '!Push'"),
    "binary tag on a string": ("controller:\n  factory: !!binary aGk=\n", "controller.factory: unsupported YAML tag"),
    "key given twice": ("duration: 3\nduration: 4\n", "'duration' is given twice"),
    "nested key given twice": ("contact:\n  friction: 1\n  friction: 2\n", "'contact.friction' is given twice"),
    "params key given twice": ("controller:\n  params: {kp: 1, kp: 2}\n", "'controller.params.kp' is given twice"),
    "YAML alias": ("controller:\n  params:\n    a: &x [1, 2]\n    b: *x\n", "aliases"),
    "list at the top": ("- 1\n- 2\n", "expected a mapping of fields"),
    "word at the top": ("hello\n", "expected a mapping of fields"),
    "numeric key": ("contact:\n  3: 1\n", "unknown field 'contact.3'"),
    "true for a number": ("contact:\n  friction: true\n", "contact.friction: expected a number"),
    "number for true or false": ("numerics:\n  implicit_damping: 1\n", "expected true or false"),
    "number for legs that collide": ("contact:\n  legs_collide: 3\n", "contact.legs_collide: expected true or false"),
    "blocks as a mapping": ("actuation:\n  dofs:\n    knee:\n      flexor: {level: 3}\n", "expected a list"),
    "NaN initial joint rate": ("initial_state:\n  joint_velocities: {right_knee: .nan}\n", "must be finite"),
    "negative hysteresis": ("passive:\n  hysteresis_fraction: -0.1\n", "hysteresis_fraction"),
    "control period between steps": ("gym:\n  control_period: 0.0123\n", "whole number of plant steps"),
    "log of nothing": ("log:\n  outputs: []\n", "must hold hat_wrench"),
    "pelvis fraction past one": ("fall:\n  pelvis_height_fraction: 1.5\n", "pelvis_height_fraction"),
    "feet 10 cm into the ground": ("initial_state:\n  foot_penetration: 0.1\n", "foot_penetration"),
    "NaN reference angle": ("hat_controller:\n  reference_rpy: [0, .nan, 0]\n", "reference_rpy[1] must be finite"),
    "push with two force components": ("disturbances:\n  - !Push {force: [100, 0], start_time: 1}\n",
                                       "force needs 3 components"),
    "push of negative duration": ("disturbances:\n  - !Push {force: [100, 0, 0], duration: -0.1, start_time: 1}\n",
                                  "duration must be > 0"),
    "push on no leg": ("disturbances:\n  - !Push {force: [100, 0, 0], cycle: 2, leg: middle}\n",
                       "leg must be 'right' or 'left'"),
    "push at cycle 0": ("disturbances:\n  - !Push {force: [100, 0, 0], cycle: 0}\n", "cycle must be >= 1"),
    "push at 100 %": ("disturbances:\n  - !Push {force: [100, 0, 0], cycle: 2, percent: 100}\n",
                      "percent must be in [0, 100)"),
    "push before time began": ("disturbances:\n  - !Push {force: [100, 0, 0], start_time: -1}\n",
                               "start_time must be >= 0"),
    "a ground among the disturbances": ("disturbances:\n  - !Payload {mass: 5}\n  - !Ground {roll_deg: 1}\n",
                                        "bad.yaml:3: disturbances[1]: !Ground is no longer a disturbance: give the "
                                        "ground as the `ground:` section"),
    "ground of no friction": ("ground: {friction: 0}\n", "ground.friction must be > 0"),
    "misspelled ground field": ("ground: {pitch: 2}\n", "unknown field 'ground.pitch'"),
    "payload offset of two": ("disturbances:\n  - !Payload {mass: 5, offset: [0, 0]}\n", "offset needs 3"),
    "payload a kilometre off": ("disturbances:\n  - !Payload {mass: 1, offset: [1000, 0, 0]}\n",
                                "offset must lie within 2 m"),
    "a sensor delay of hours": ("controller:\n  sensor_delay: 1.0e+300\n", "controller.sensor_delay must be <= 1 s"),
    "payload on an unknown body": ("disturbances:\n  - !Payload {body: head, mass: 5}\n", "unknown body 'head'"),
    "shipped controller misspelled": ("controller:\n  factory: balanse\n", "package.module:function"),
    "a module's function as controller": ("controller:\n  factory: json:loads\n",
                                          "json.loads is not a controller factory"),
    "the shell as controller": ("controller:\n  factory: os:system\n", "controller 'os:system'"),
    "unknown stride param": ("controller:\n  factory: stride\n  params: {kq: 3}\n", "controller.params.kq"),
    "negative balance gain": ("controller:\n  factory: balance\n  params: {pitch_kd: -5}\n", "pitch_kd"),
    "a list for a key": ("? [a, b]\n: 1\n", "a key must be a plain name"),
    "a mapping for a key in params": ("controller:\n  params: {? {a: 1}: 3}\n", "a key must be a plain name"),
    "nested forty deep": ("duration: " + "[" * 40 + "]" * 40 + "\n", "nested deeper than"),
    "nested thirty thousand deep": ("duration: " + "[" * 30000 + "]" * 30000 + "\n", "nested too deep"),
    "a number too large for a double": ("duration: 1" + "0" * 400 + "\n", "a number a double can hold"),
    "a cycle too large for an integer": ("disturbances:\n  - !Push {force: [1, 0, 0], "
                                         "cycle: 99999999999999999999999}\n", "an integer within"),
    "unknown contact surface": ("plant:\n  contact_surface_representation: blah\n", "contact_surface_representation"),
    "a control character": ("contact:\n  friction: \x1b\n", "unacceptable character"),
    "a NUL byte": ("duration: 3\x00\n", "unacceptable character"),
}

WALK = ["walk", "--duration", "0.3", "--no-replay", "--quiet"]
OPTIMIZE = ["optimize", "--preset", "robust", "--quiet", "--space"]
BAD_ARGUMENTS = {
    "missing config": (WALK + ["--config", "/nonexistent/scenario.yaml"], "config file not found"),
    "config is a folder": (WALK + ["--config", "/tmp"], "config file not found"),
    "zero duration": (["walk", "--duration", "0", "--quiet"], "--duration must be a positive number"),
    "negative duration": (["walk", "--duration", "-2", "--quiet"], "--duration must be a positive number"),
    "NaN duration": (["walk", "--duration", "nan", "--quiet"], "--duration must be a positive number"),
    "empty output name": (WALK + ["--out", ""], "output folder name is empty"),
    "sweep scheduler not a URL": (["sweep", "--scheduler", "notaurl", "--quiet"], "tcp://HOST:PORT"),
    "sweep repeated levels": (["sweep", "--levels", "165,165", "--quiet"], "levels repeat"),
    "sweep empty level": (["sweep", "--levels", "165,,2", "--quiet"], "none empty"),
    "sweep word level": (["sweep", "--levels", "165,abc", "--quiet"], "comma-separated numbers"),
    "sweep infinite level": (["sweep", "--parameter", "contact.point_stiffness", "--levels", "2e5,inf", "--quiet"],
                             "finite"),
    "sweep over duration": (["sweep", "--parameter", "duration", "--levels", "1,3", "--quiet"], "--duration"),
    "sweep unknown parameter": (["sweep", "--parameter", "hat_controller.gain", "--quiet"], "hat_controller.gain"),
    "sweep zero workers": (["sweep", "--workers", "0", "--quiet"], "--workers must be in [1, "),
    "tune population of one": (["tune", "--popsize", "1", "--quiet"], "--popsize must be >= 2"),
    "tune NaN duration": (["tune", "--duration", "nan", "--quiet"], "--duration must be a positive number"),
    "unknown controller module": (WALK + ["--controller", "no_such_module:make"], "cannot import 'no_such_module'"),
    "controller without a function": (WALK + ["--controller", "biped_drake.control:nothing"], "no function"),
    "evaluate missing suite": (["evaluate", "--suite", "/nonexistent/suite.yaml", "--quiet"], "suite file not found"),
    "design missing file": (["design", "--design", "/nonexistent.yaml", "--quiet"], "design file not found"),
    "design zero blocks": (["design", "--blocks", "0", "--quiet"], "--blocks must be >= 1"),
    # Output folders: a run replaces only an earlier run's folder.
    "walk into the current folder": (WALK + ["--out", "."], "holds the current folder"),
    "walk into a parent of the current folder": (WALK + ["--out", ".."], "holds the current folder"),
    "walk into a folder of the user's": (WALK + ["--out", "{project}"], "that no run wrote (first: notes.txt)"),
    "sweep into a folder of the user's": (["sweep", "--levels", "160", "--quiet", "--out", "{project}"],
                                          "that no run wrote"),
    "evaluate into a folder of the user's": (["evaluate", "--quiet", "--out", "{project}"], "that no run wrote"),
    # Numbers and workers.
    "negative levels read as levels": (["sweep", "--parameter", "contact.friction", "--levels", "-5,1", "--quiet"],
                                       "contact.friction must be > 0"),
    "sweep levels of commas": (["sweep", "--levels", ",,", "--quiet"], "none empty"),
    "sweep infinite duration": (["sweep", "--duration", "inf", "--quiet"], "--duration must be a positive number"),
    "sweep a thousand workers": (["sweep", "--workers", "1000", "--quiet"], "--workers must be in [1, "),
    "evaluate a thousand workers": (["evaluate", "--workers", "1000", "--quiet"], "--workers must be in [1, "),
    "tune no workers": (["tune", "--workers", "0", "--quiet"], "--workers must be in [1, "),
    "tune no generations": (["tune", "--generations", "0", "--quiet"], "--generations must be >= 1"),
    "evaluate zero duration": (["evaluate", "--duration", "0", "--quiet"], "--duration must be a positive number"),
    "scheduler over HTTP": (["evaluate", "--scheduler", "http://localhost:8786", "--quiet"], "tcp://HOST:PORT"),
    "scheduler without a port": (["evaluate", "--scheduler", "tcp://localhost", "--quiet"], "tcp://HOST:PORT"),
    "scheduler with a word for a port": (["sweep", "--scheduler", "tcp://localhost:port", "--quiet"],
                                         "tcp://HOST:PORT"),
    # Suites: a trial's name names its replay's folder.
    "trial named up and out": (["evaluate", "--replays", "--suite", "{suite:up_and_out}", "--quiet"],
                               "trial name '../X'"),
    "trial named by an absolute path": (["evaluate", "--suite", "{suite:absolute}", "--quiet"],
                                        "trial name '/abs/path'"),
    "trial named with a slash": (["evaluate", "--suite", "{suite:slash}", "--quiet"], "trial name 'a/b'"),
    "trial named index.html": (["evaluate", "--suite", "{suite:index}", "--quiet"], "name of a scorecard file"),
    "trial named manifest.json": (["evaluate", "--suite", "{suite:manifest}", "--quiet"], "name of a scorecard file"),
    "trials named alike but for case": (["evaluate", "--suite", "{suite:case}", "--quiet"], "a name of its own"),
    "suite of no trials": (["evaluate", "--suite", "{suite:empty}", "--quiet"], "the suite has no trials"),
    "suite with an untagged push": (["evaluate", "--suite", "{suite:untagged}", "--quiet"], "needs a tag"),
    "suite with a !Ground disturbance": (["evaluate", "--suite", "{suite:ground_tag}", "--quiet"],
                                         "suite_ground_tag.yaml:2: trials[0].disturbances[0]: !Ground is no longer"),
    "suite of NaN seconds": (["evaluate", "--suite", "{suite:nan}", "--quiet"], "duration must be"),
    "suite is a folder": (["evaluate", "--suite", "/tmp", "--quiet"], "suite file not found"),
    "trial with a bad push": (["evaluate", "--suite", "{suite:bad_push}", "--quiet"], "trial 'p'"),
    # Controllers named on the command line: only marked factories, read before they run.
    "the shell as controller": (WALK + ["--controller", "os:system"], "controller 'os:system'"),
    "an unmarked function as controller": (WALK + ["--controller", "faulty_ctl:unmarked"],
                                           "faulty_ctl.unmarked is not a controller factory"),
    "an unmarked module never runs": (WALK + ["--controller", "side_effect_ctl:make"], "not a controller factory"),
    "controller with a syntax error": (WALK + ["--controller", "syntax_error_ctl:make"], "syntax_error_ctl.py:3"),
    "controller that raises at import": (WALK + ["--controller", "import_error_ctl:make"],
                                         "importing 'import_error_ctl' failed: RuntimeError: boom at import"),
    "controller whose calc raises": (WALK + ["--controller", "faulty_ctl:raises_in_calc"],
                                     "the simulation stopped at t = 0.000 s: RuntimeError: boom in calc"),
    "controller that outputs NaN": (WALK + ["--controller", "faulty_ctl:nan_output"],
                                    "activation lumbar_extension_flexor is nan N·m"),
    "controller that outputs inf": (WALK + ["--controller", "faulty_ctl:inf_output"], "is inf N·m"),
    "controller that outputs a negative moment": (WALK + ["--controller", "faulty_ctl:negative_output"],
                                                  "is -1 N·m at t = 0.000 s"),
    "controller factory that raises": (WALK + ["--controller", "faulty_ctl:factory_raises"],
                                       "failed: ValueError: bad gain"),
    "controller factory that returns a number": (WALK + ["--controller", "faulty_ctl:returns_a_number"],
                                                 "returned int, not a Drake System"),
    "controller with an unknown input": (WALK + ["--controller", "faulty_ctl:unknown_input"],
                                         "controller input 'wind'"),
    "controller of the wrong size": (WALK + ["--controller", "faulty_ctl:wrong_size"], "port 'activation' has 3"),
    "sweep with an unknown controller": (["sweep", "--controller", "no_such_module:make", "--quiet"],
                                         "cannot import 'no_such_module'"),
    # Batches check their controller once, before any trial runs.
    "evaluate with an unknown stride param": (["evaluate", "--config", "{config:stride_kq}", "--quiet"],
                                              "controller.params.kq"),
    "evaluate with a missing controller module": (["evaluate", "--config", "{config:missing_module}", "--quiet"],
                                                  "cannot import 'gone_module'"),
    "sweep with an unknown stride param": (["sweep", "--levels", "160", "--config", "{config:stride_kq}", "--quiet"],
                                           "controller.params.kq"),
    "tune with an unknown balance param": (["tune", "--config", "{config:balance_zz}", "--quiet"],
                                           "config_balance_zz.yaml:1: unknown field 'controller.params.zz'"),
    "evaluate where every trial crashes": (["evaluate", "--suite", "{suite:two_short}", "--controller",
                                            "faulty_ctl:raises_in_calc", "--workers", "2", "--quiet"],
                                           "every one of the 2 runs crashed"),
    # --set PATH=VALUE
    "set an unknown field": (WALK + ["--set", "hat_controller.gain=3"], "no field 'hat_controller.gain'"),
    "set a word for a number": (WALK + ["--set", "contact.friction=high"], "takes a number, got 'high'"),
    "set without a value": (WALK + ["--set", "contact.friction"], "--set takes PATH=VALUE"),
    "set an empty value": (WALK + ["--set", "ground.friction="], "--set takes PATH=VALUE (null to unset"),
    "set a negative friction": (["sweep", "--set", "contact.friction=-1", "--quiet"], "contact.friction must be > 0"),
    "set a list for a number": (["evaluate", "--set", "duration=[1, 2]", "--quiet"], "takes a number"),
    "set a fraction for an integer": (WALK + ["--set", "controller.sensor_noise.seed=1.5"], "takes an integer"),
    "set a delay between steps": (WALK + ["--set", "controller.sensor_delay=0.0123"], "whole number of plant steps"),
    "set a cap on no joint": (WALK + ["--config", "{config:cap_elbow}"], "actuation.max_moment: 'elbow'"),
    "set a cap of nothing": (WALK + ["--config", "{config:cap_zero}"], "actuation.max_moment.knee must be > 0"),
    # Output folders the red team found.
    "walk into a symbolic link": (WALK + ["--out", "{symlink}"], "is a symbolic link"),
    "walk into a name too long": (WALK + ["--out", "a" * 251], "name is too long"),
    "sweep levels that print alike": (["sweep", "--levels", "100,100.0000001", "--replays", "--quiet"],
                                      "print alike"),
    # Controllers that exit, or that another module exports.
    "controller re-exported from another module": (WALK + ["--controller", "reexport_ctl:make"],
                                                   "imports 'make' from another module"),
    "a tool's main as controller": (WALK + ["--controller", "unittest.__main__:main"], "imports 'main'"),
    "controller factory that exits": (WALK + ["--controller", "faulty_ctl:exits"], "failed: SystemExit"),
    "controller whose calc exits": (WALK + ["--controller", "faulty_ctl:exits_in_calc"],
                                    "the simulation stopped at t = 0.000 s: SystemExit"),
    # argparse's own errors, in one line too.
    "workers not an integer": (["sweep", "--workers", "1.5", "--quiet"], "invalid int value: '1.5'"),
    "duration without a value": (["walk", "--duration"], "expected one argument"),
    "unknown command": (["stroll"], "invalid choice: 'stroll'"),
    "unknown option": (WALK + ["--fast"], "unrecognized arguments: --fast"),
    "tune seed below zero": (["tune", "--seed", "-1", "--quiet"], "--seed must be in [0, 2**32)"),
    "tune a hundred million candidates": (["tune", "--popsize", "100000000", "--quiet"], "--popsize must be <="),
    "trial name ending in a newline": (["evaluate", "--suite", "{suite:newline}", "--quiet"], "trial name"),
    # biped-drake optimize
    "optimize a space of nothing": (OPTIMIZE + ["{space:empty}"], "the space has no parameters"),
    "optimize an unknown path": (OPTIMIZE + ["{space:unknown}"], "no field 'hat_controller.gain'"),
    "optimize a path into a list out of range": (OPTIMIZE + ["{space:out_of_range}"], "has no such item"),
    "optimize inverted bounds": (OPTIMIZE + ["{space:inverted}"], "needs finite bounds lower < upper"),
    "optimize a start outside": (OPTIMIZE + ["{space:outside}"], "start 5.0 is outside [0.5, 1.5]"),
    "optimize a log scale through zero": (OPTIMIZE + ["{space:log_zero}"], "a log scale needs lower > 0"),
    "optimize a text field": (OPTIMIZE + ["{space:text}"], "not a numeric field"),
    "optimize a population of one": (OPTIMIZE + ["{space:friction}", "--popsize", "1"], "--popsize must be >= 2"),
    "optimize no generations": (OPTIMIZE + ["{space:friction}", "--generations", "0"], "--generations must be >= 1"),
    "optimize an objective of nothing": (["optimize", "--space", "{space:friction}", "--objective",
                                          "{objective:empty}", "--quiet"], "the objective has no terms"),
    "optimize an unknown metric": (["optimize", "--space", "{space:friction}", "--objective", "{objective:unknown}",
                                    "--quiet"], "'happiness' is no scorecard column"),
    "optimize an unknown preset": (["optimize", "--space", "{space:friction}", "--preset", "fast", "--quiet"],
                                   "known presets are robust"),
    "optimize no objective": (["optimize", "--space", "{space:friction}", "--quiet"], "give --objective FILE or"),
    "optimize a resume of nothing": (OPTIMIZE + ["{space:friction}", "--resume"], "holds no checkpoint"),
    "optimize a missing space": (OPTIMIZE + ["/nonexistent/space.yaml"], "space file not found"),
    # biped-drake check
    "check a missing log": (["check", "/nonexistent/log.npz"], "cannot read /nonexistent/log.npz"),
    "check a text file": (["check", "{text_file}"], "notes.txt is not an .npz file"),
    "check negative strides": (["check", "{text_file}", "--min-strides", "-5"], "--min-strides"),
    "check NaN duration": (["check", "{text_file}", "--duration", "nan"], "--duration"),
    "check a device": (["check", "/dev/zero"], "/dev/zero is not a file"),
}

SPACES = {
    "empty": "parameters: []\n",
    "unknown": "parameters:\n  - {path: hat_controller.gain, lower: 0, upper: 1}\n",
    "out_of_range": 'parameters:\n  - {path: "actuation.dofs.knee.flexor[99].level", lower: 0, upper: 1}\n',
    "inverted": "parameters:\n  - {path: contact.friction, lower: 2, upper: 1}\n",
    "outside": "parameters:\n  - {path: contact.friction, lower: 0.5, upper: 1.5, start: 5}\n",
    "log_zero": "parameters:\n  - {path: contact.friction, lower: 0, upper: 1.5, log: true}\n",
    "text": "parameters:\n  - {path: plant.contact_model, lower: 0, upper: 1}\n",
    "friction": "parameters:\n  - {path: contact.friction, lower: 0.5, upper: 1.5}\n",
}
OBJECTIVES = {
    "empty": "terms: []\n",
    "unknown": "terms:\n  - {metric: happiness}\n",
}
SUITES = {
    "up_and_out": "trials:\n  - {name: ../X}\n",
    "absolute": "trials:\n  - {name: /abs/path}\n",
    "slash": "trials:\n  - {name: a/b}\n",
    "index": "trials:\n  - {name: index.html}\n",
    "manifest": "trials:\n  - {name: manifest.json}\n",
    "case": "trials:\n  - {name: Nominal}\n  - {name: nominal}\n",
    "empty": "duration: 1\ntrials: []\n",
    "untagged": "trials:\n  - {name: p, disturbances: [{force: [100, 0, 0], start_time: 1}]}\n",
    "ground_tag": "trials:\n  - {name: slope_up_2deg, disturbances: [!Ground {pitch_deg: 2}]}\n",
    "nan": "duration: .nan\ntrials:\n  - {name: nominal}\n",
    "bad_push": "trials:\n  - {name: p, disturbances: [!Push {body: arm, force: [1, 0, 0], start_time: 1}]}\n",
    "two_short": "duration: 0.2\ntrials:\n  - {name: a}\n  - {name: b}\n",
    "newline": 'trials:\n  - {name: "abc\\n"}\n',
}
CONFIGS = {
    "stride_kq": "controller: {factory: stride, params: {kq: 3}}\n",
    "missing_module": "controller: {factory: 'gone_module:make'}\n",
    "balance_zz": "controller: {factory: balance, params: {zz: 1}}\n",
    "cap_elbow": "actuation: {max_moment: {elbow: 100}}\n",
    "cap_zero": "actuation: {max_moment: {knee: 0}}\n",
}

# Controller modules that a user might write, each wrong in its own way.
FAULTY_CONTROLLERS = {
    "faulty_ctl.py": """
import os
import signal

import numpy as np
from pydrake.systems.framework import LeafSystem

from biped_drake.config import Push
from biped_drake.control import controller_factory


class Emits(LeafSystem):
    def __init__(self, walker, value=None, size=None, inputs=()):
        super().__init__()
        n = size or 2 * walker.n
        for name in inputs:
            self.DeclareVectorInputPort(name, 3)
        self._value = value
        self.DeclareVectorOutputPort("activation", n, self._calc)

    def _calc(self, context, output):
        if self._value is None:
            raise RuntimeError("boom in calc")
        output.SetFromVector(np.full(output.size(), self._value))


@controller_factory
def raises_in_calc(walker):
    return Emits(walker)


@controller_factory
def nan_output(walker):
    return Emits(walker, np.nan)


@controller_factory
def inf_output(walker):
    return Emits(walker, np.inf)


@controller_factory
def negative_output(walker):
    return Emits(walker, -1.0)


@controller_factory
def factory_raises(walker):
    raise ValueError("bad gain")


@controller_factory
def returns_a_number(walker):
    return 3


@controller_factory
def unknown_input(walker):
    return Emits(walker, 10.0, inputs=["wind"])


@controller_factory
def wrong_size(walker):
    return Emits(walker, 10.0, size=3)


@controller_factory
def exits(walker):
    raise SystemExit(3)


class ExitsInCalc(Emits):
    def _calc(self, context, output):
        raise SystemExit(7)


@controller_factory
def exits_in_calc(walker):
    return ExitsInCalc(walker, 10.0)


@controller_factory
def dies_with_a_push(walker):
    # A crash inside the worker (as the OOM killer or a C++ abort would), in the push trial only.
    if any(isinstance(d, Push) for d in walker.scenario.disturbances):
        os.kill(os.getpid(), signal.SIGKILL)
    return Emits(walker, 10.0)


def unmarked(walker):
    return Emits(walker, 10.0)
""",
    "reexport_ctl.py": "from faulty_ctl import raises_in_calc as make  # noqa: F401\n",
    "syntax_error_ctl.py": "from biped_drake.control import controller_factory\n@controller_factory\ndef make(:\n",
    "import_error_ctl.py": ("from biped_drake.control import controller_factory\n"
                            "raise RuntimeError('boom at import')\n\n"
                            "@controller_factory\ndef make(walker):\n    pass\n"),
    # Importing it would leave a file behind: the check reads it without running it.
    "side_effect_ctl.py": ("from pathlib import Path\n"
                           "Path(__file__).with_name('side_effect_ran').write_text('imported')\n\n"
                           "def make(walker):\n    pass\n"),
}





@pytest.fixture(scope="module")
def controllers(tmp_path_factory):
    """A folder of FAULTY_CONTROLLERS, on the Python path for this module's tests."""
    folder = tmp_path_factory.mktemp("controllers")
    for name, text in FAULTY_CONTROLLERS.items():
        (folder / name).write_text(text)
    sys.path.insert(0, str(folder))
    yield folder
    sys.path.remove(str(folder))
    assert not (folder / "side_effect_ran").exists()  # the unmarked module never ran


def run_main(args, cwd=None):
    """`cli.main(args)` in this process: (exit status, stderr)."""
    err = io.StringIO()
    previous = os.getcwd()
    try:
        if cwd is not None:
            os.chdir(cwd)
        with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
            try:
                status = main(args)
            except SystemExit as e:  # argparse's own errors
                status = e.code
    finally:
        os.chdir(previous)
    return subprocess.CompletedProcess(args, status, "", err.getvalue())


def run_cli(*args, cwd=None, **kwargs):
    return subprocess.run([sys.executable, "-m", "biped_drake.cli", *args], capture_output=True, text=True, cwd=cwd,
                          **kwargs)


def snapshot(folder: Path):
    """{relative path: bytes} of everything in `folder` and beside it (staging, temporaries)."""
    out = {str(p.relative_to(folder.parent)): p.read_bytes() for p in folder.parent.rglob("*") if p.is_file()}
    out.update({str(p.relative_to(folder.parent)) + "/": b"" for p in folder.parent.rglob("*") if p.is_dir()})
    return out


@pytest.fixture(scope="module")
def earlier_run(tmp_path_factory):
    """A folder holding a complete earlier walk."""
    folder = tmp_path_factory.mktemp("earlier") / "run"
    assert main(["walk", "--duration", "0.3", "--out", str(folder), "--quiet"]) == 0
    return folder


@pytest.fixture
def run_folder(earlier_run, tmp_path):
    import shutil

    folder = tmp_path / "box" / "run"
    shutil.copytree(earlier_run, folder)
    for project in ("user", "project"):  # the user's working folder, and another of theirs
        (folder.parent / project / "src").mkdir(parents=True)
        (folder.parent / project / "notes.txt").write_text("a user's notes")
        (folder.parent / project / "src" / "main.py").write_text("print('mine')\n")
    return folder


def assert_one_clean_line(result, needle):
    assert result.returncode == 2, result.stderr
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("biped-drake: error:"), result.stderr
    assert needle in lines[0], lines[0]
    assert "Traceback" not in result.stderr


@pytest.mark.parametrize("case", sorted(BAD_CONFIGS))
def test_bad_config(case, run_folder, tmp_path, controllers):
    text, needle = BAD_CONFIGS[case]
    config = tmp_path / "bad.yaml"
    config.write_text(text)
    before = snapshot(run_folder)
    assert_one_clean_line(run_main([*WALK, "--config", str(config), "--out", str(run_folder)]), needle)
    assert snapshot(run_folder) == before


def materialize(args, folder: Path):
    """The arguments with their {placeholders} written out as files in `folder`."""
    out = []
    for arg in args:
        if arg.startswith(("{suite:", "{config:", "{space:", "{objective:")):
            kind, name = arg[1:-1].split(":")
            path = folder / f"{kind}_{name}.yaml"
            path.write_text({"suite": SUITES, "config": CONFIGS, "space": SPACES, "objective": OBJECTIVES}[kind][name])
            arg = str(path)
        elif arg == "{text_file}":
            arg = str(folder / "notes.txt")
            Path(arg).write_text("not a log\n")
        elif arg == "{project}":
            arg = str(folder / "project")
        elif arg == "{symlink}":
            arg = str(folder / "link")
            os.symlink(folder / "empty", arg)
            (folder / "empty").mkdir()
        out.append(arg)
    return out


@pytest.mark.parametrize("case", sorted(BAD_ARGUMENTS))
def test_bad_arguments(case, run_folder, controllers):
    args, needle = BAD_ARGUMENTS[case]
    args = materialize(args, run_folder.parent)
    before = snapshot(run_folder)
    if "--out" not in args and args[0] != "check":
        args = [*args, "--out", str(run_folder)]
    # From inside the user's project folder: `--out .` must not touch it.
    assert_one_clean_line(run_main(args, cwd=run_folder.parent / "user"), needle)
    assert snapshot(run_folder) == before


def test_catalogue_is_large_enough():
    assert len(BAD_CONFIGS) + len(BAD_ARGUMENTS) > 120


def test_the_entry_point_says_one_line(run_folder):
    """The catalogue's cases through the installed module, as a terminal runs them."""
    before = snapshot(run_folder)
    assert_one_clean_line(run_cli(*WALK, "--controller", "os:system", "--out", str(run_folder)), "os:system")
    assert_one_clean_line(run_cli(*WALK, "--out", "."), "holds the current folder")
    assert snapshot(run_folder) == before


def test_output_path_that_is_a_file(tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("keep me")
    assert_one_clean_line(run_cli(*WALK, "--out", str(blocker)), "is a file")
    assert_one_clean_line(run_cli(*WALK, "--out", str(blocker / "o")), "output folder")
    assert blocker.read_text() == "keep me"


def test_design_out_is_an_existing_folder(run_folder):
    before = snapshot(run_folder)
    assert_one_clean_line(run_cli("design", "--out", str(run_folder), "--quiet"), "must name a YAML file")
    assert snapshot(run_folder) == before


def test_closed_stdout_is_one_line(tmp_path):
    with subprocess.Popen([sys.executable, "-m", "biped_drake.cli", *WALK[:-1], "--out", str(tmp_path / "o")],
                          stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True) as p:
        p.stdout.close()  # as `| head -c0` does
        stderr = p.stderr.read()
    errors = [line for line in stderr.splitlines() if line.startswith("biped-drake:")]  # beside the progress bar
    assert p.returncode == 2 and "Traceback" not in stderr and len(errors) == 1
    assert (tmp_path / "o" / "log.npz").is_file()  # the outputs were written before the summary


# ---------------------------------------------------------------- faults


def test_interrupt_during_the_write_leaves_the_earlier_run(run_folder, monkeypatch):
    before = snapshot(run_folder)
    real = outputs.write_walk

    def write_then_sigterm(result, staging):
        real(result, staging)  # every file written to staging, then the signal arrives
        os.kill(os.getpid(), signal.SIGTERM)

    monkeypatch.setattr(outputs, "write_walk", write_then_sigterm)
    assert main(["walk", "--duration", "0.2", "--no-replay", "--quiet", "--out", str(run_folder)]) == 130
    assert snapshot(run_folder) == before


def test_sigterm_during_the_simulation(run_folder):
    before = snapshot(run_folder)
    p = subprocess.Popen([sys.executable, "-m", "biped_drake.cli", "walk", "--duration", "60", "--no-replay",
                          "--quiet", "--out", str(run_folder)], stderr=subprocess.PIPE, text=True)
    time.sleep(4.0)
    p.send_signal(signal.SIGTERM)
    _, stderr = p.communicate(timeout=30)
    assert p.returncode == 130 and "Traceback" not in stderr
    assert snapshot(run_folder) == before


def test_a_new_run_replaces_every_file_of_the_old(run_folder):
    assert (run_folder / "replay.html").exists()
    assert main(["walk", "--duration", "0.2", "--no-replay", "--quiet", "--out", str(run_folder)]) == 0
    assert not (run_folder / "replay.html").exists()  # no stale replay beside the new log
    assert not [p for p in run_folder.parent.iterdir() if p.name.startswith(".")]


def test_a_folder_held_by_another_run_is_refused(run_folder):
    before = snapshot(run_folder)
    with outputs.OutputFolder(run_folder):
        result = run_cli(*WALK, "--out", str(run_folder))
        after = {k: v for k, v in snapshot(run_folder).items() if "biped-drake-lock" not in k}
    assert_one_clean_line(result, "being written by another run")
    assert after == before


def test_a_run_that_cannot_write_keeps_its_outputs(tmp_path, monkeypatch, capsys):
    def refuse(*args, dir=None, **kwargs):
        if dir is not None:
            raise PermissionError(13, "Permission denied")
        return real(*args, **kwargs)

    real = outputs.tempfile.mkdtemp
    monkeypatch.setattr(outputs.tempfile, "mkdtemp", refuse)
    out = tmp_path / "o"
    assert main(["walk", "--duration", "0.2", "--no-replay", "--quiet", "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "Permission denied" in err and "kept in" in err
    kept = Path(err.split("kept in ")[1])
    assert (kept / "log.npz").is_file() and (kept / "metrics.json").is_file()
    assert not out.exists()


def test_sigterm_to_a_sweep_leaves_no_worker(tmp_path):
    p = subprocess.Popen([sys.executable, "-m", "biped_drake.cli", "sweep", "--levels", "150,180", "--duration", "60",
                          "--workers", "2", "--quiet", "--out", str(tmp_path / "s")],
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    def child_pids():
        out = []
        for task in Path(f"/proc/{p.pid}/task").iterdir():
            try:
                out += [int(c) for c in (task / "children").read_text().split()]
            except FileNotFoundError:  # a thread that ended as we read
                pass
        return out

    children = []
    for _ in range(300):  # wait for the pool's workers to start (seconds on a loaded machine)
        time.sleep(0.1)
        children = child_pids()
        if len(children) >= 2:
            break
    time.sleep(1.0)
    p.send_signal(signal.SIGTERM)
    _, stderr = p.communicate(timeout=30)
    assert p.returncode == 130 and "Traceback" not in stderr
    time.sleep(0.5)
    alive = [c for c in children
             if Path(f"/proc/{c}").exists() and "Z" not in Path(f"/proc/{c}/stat").read_text().split()[2]]
    assert children and not alive
    assert not (tmp_path / "s").exists()


# ---------------------------------------------------------------- batches


def test_a_killed_worker_loses_only_its_trial(controllers, tmp_path):
    """A worker SIGKILLed inside its trial (as the OOM killer does): that trial is a crash
    naming the signal, every other trial runs, and the batch says so with exit status 1."""
    import json

    suite = tmp_path / "suite.yaml"
    suite.write_text("duration: 0.3\ntrials:\n  - {name: a}\n"
                     "  - {name: p, disturbances: [!Push {force: [100, 0, 0], start_time: 0.1}]}\n  - {name: b}\n")
    out = tmp_path / "o"
    result = run_main(["evaluate", "--suite", str(suite), "--controller", "faulty_ctl:dies_with_a_push",
                       "--workers", "2", "--quiet", "--out", str(out)])
    assert result.returncode == 1, result.stderr
    assert result.stderr.count("\n") == 1 and "1 of 3 trials crashed" in result.stderr
    rows = {row["trial"]: row for row in json.loads((out / "scorecard.json").read_text())["trials"]}
    assert rows["a"]["ok"] and rows["b"]["ok"]
    assert not rows["p"]["ok"] and "killed by SIGKILL" in rows["p"]["error"]


def test_a_push_that_never_acted_is_not_applied(tmp_path):
    """A trial that ends before its push (a gait event never reached, or a push cut off
    by the trial's end) survives no push: the scorecard says "not applied"."""
    import json

    suite = tmp_path / "suite.yaml"
    suite.write_text("duration: 1.0\ntrials:\n"
                     "  - {name: early, disturbances: [!Push {force: [100, 0, 0], start_time: 0.2}]}\n"
                     "  - {name: late, disturbances: [!Push {force: [800, 0, 0], cycle: 4, percent: 10}]}\n"
                     "  - {name: cut, disturbances: [!Push {force: [0, 800, 0], start_time: 0.95}]}\n")
    out = tmp_path / "o"
    assert main(["evaluate", "--suite", str(suite), "--workers", "2", "--quiet", "--out", str(out)]) == 0
    card = json.loads((out / "scorecard.json").read_text())
    assert card["pushes_not_applied"] == ["late", "cut"]
    assert card["largest_impulse_survived_N_s"] == {"forward": 10.0}
    assert [row["push_applied"] for row in card["trials"]] == [True, False, False]


@pytest.mark.parametrize("server", ["silent listener", "HTTP server"])
def test_a_scheduler_that_is_not_one_fails_in_time(server, monkeypatch, tmp_path):
    """--scheduler at something that never answers as Dask does ends within the connect
    timeout (shortened here; the shipped one is under 30 s)."""
    from http.server import SimpleHTTPRequestHandler, ThreadingHTTPServer

    assert batch.DASK_CONNECT_TIMEOUT < 30
    monkeypatch.setattr(batch, "DASK_CONNECT_TIMEOUT", 2.0)
    if server == "HTTP server":
        class Quiet(SimpleHTTPRequestHandler):
            def log_message(self, *args):  # the Dask handshake it refuses is no news
                pass

        httpd = ThreadingHTTPServer(("127.0.0.1", 0), Quiet)  # a handler never blocks shutdown
        port, serve, stop = httpd.server_address[1], httpd.serve_forever, httpd.shutdown
    else:
        listener = socket.socket()
        listener.bind(("127.0.0.1", 0))
        listener.listen()
        port, held = listener.getsockname()[1], []
        serve, stop = lambda: held.append(listener.accept()), listener.close
    threading.Thread(target=serve, daemon=True).start()
    start = time.monotonic()
    try:
        result = run_main(["evaluate", "--scheduler", f"tcp://127.0.0.1:{port}", "--quiet",
                           "--out", str(tmp_path / "o")])
    finally:
        stop()
    assert time.monotonic() - start < 10
    assert_one_clean_line(result, "cannot reach the Dask scheduler")


def test_a_dask_worker_that_cannot_import_the_controller(controllers, tmp_path):
    """The client imports the controller (it is on its path), the cluster's workers cannot."""
    distributed = pytest.importorskip("distributed")
    (tmp_path / "client_only_ctl.py").write_text(
        FAULTY_CONTROLLERS["faulty_ctl.py"] + "\n\n@controller_factory\ndef make(walker):\n"
        "    return Emits(walker, 10.0)\n")
    suite = tmp_path / "suite.yaml"
    suite.write_text("duration: 0.2\ntrials:\n  - {name: a}\n")
    with distributed.LocalCluster(n_workers=1, threads_per_worker=1, processes=True, dashboard_address=None,
                                  host="127.0.0.1") as cluster:
        result = run_cli("evaluate", "--suite", str(suite), "--controller", "client_only_ctl:make", "--scheduler",
                         cluster.scheduler_address, "--quiet", "--out", str(tmp_path / "o"),
                         env={**os.environ, "PYTHONPATH": str(tmp_path)})
    assert_one_clean_line(result, "a Dask worker cannot load controller 'client_only_ctl:make'")
    assert not (tmp_path / "o").exists()


# ---------------------------------------------------------------- signals


def children_of(pid):
    tasks = Path(f"/proc/{pid}/task")
    return [int(c) for t in tasks.iterdir() for c in (t / "children").read_text().split()] if tasks.exists() else []


def alive(pids):
    """The processes of `pids` that still run (not gone, not zombies)."""
    return [p for p in pids
            if Path(f"/proc/{p}").exists() and "Z" not in Path(f"/proc/{p}/stat").read_text().split()[2]]


@pytest.fixture
def long_evaluate(tmp_path):
    """An evaluate of three 60 s trials on two workers, in a session of its own (as a
    terminal's job), once both workers run; yields the process."""
    suite = tmp_path / "suite.yaml"
    suite.write_text("duration: 60\ntrials:\n  - {name: a}\n  - {name: b}\n  - {name: c}\n")
    p = popen_hearing_ctrl_c([sys.executable, "-m", "biped_drake.cli", "evaluate", "--suite", str(suite), "--workers",
                              "2", "--quiet", "--out", str(tmp_path / "o")], stdout=subprocess.PIPE,
                             stderr=subprocess.PIPE, text=True, start_new_session=True)
    for _ in range(200):
        time.sleep(0.1)
        if len(children_of(p.pid)) >= 2:
            break
    time.sleep(1.0)  # inside their trials
    p.workers = children_of(p.pid)
    assert len(p.workers) == 2
    yield p
    with contextlib.suppress(ProcessLookupError):
        os.killpg(p.pid, signal.SIGKILL)
    p.communicate()
    assert not (tmp_path / "o").exists()


@pytest.mark.parametrize("how", ["Ctrl-C to the process group", "SIGINT to the main process",
                                 "SIGTERM to the main process"])
def test_an_interrupted_batch_ends_within_3_s_in_one_line(long_evaluate, how):
    p = long_evaluate
    start = time.monotonic()
    if how.startswith("Ctrl-C"):
        os.killpg(p.pid, signal.SIGINT)
    else:
        p.send_signal(signal.SIGINT if "SIGINT" in how else signal.SIGTERM)
    _, stderr = p.communicate(timeout=10)
    assert time.monotonic() - start < 3.0
    assert p.returncode == 130 and stderr.strip().splitlines() == [
        "biped-drake: interrupted; no output folder was changed"], stderr
    time.sleep(0.2)
    assert not alive(p.workers)


def test_a_killed_batch_leaves_no_worker(long_evaluate):
    """SIGKILL gives the main process no chance to stop its workers: they notice alone."""
    p = long_evaluate
    p.kill()
    p.communicate(timeout=10)
    for _ in range(30):
        if not alive(p.workers):
            break
        time.sleep(0.1)
    assert not alive(p.workers)


# ---------------------------------------------------------------- output folders, as the red team found them


def test_a_users_file_by_the_locks_name_is_kept(run_folder):
    lock = run_folder.with_name(f".{run_folder.name}.biped-drake-lock")
    lock.write_text("my notes")
    assert_one_clean_line(run_main([*WALK, "--out", str(run_folder)]), "is not a lock of biped-drake's")
    assert lock.read_text() == "my notes"
    lock.unlink()
    victim = run_folder.parent / "victim.txt"
    victim.write_text("mine")
    lock.symlink_to(victim)  # through a link, the lock would cut the user's file down to a pid
    assert_one_clean_line(run_main([*WALK, "--out", str(run_folder)]), "cannot lock output folder")
    assert victim.read_text() == "mine"


def test_another_tools_manifest_is_no_manifest(tmp_path):
    """A web app's manifest.json lists its files too: no run wrote them."""
    app = tmp_path / "webapp"
    app.mkdir()
    (app / "main.js").write_text("console.log(1)")
    (app / "manifest.json").write_text('{"files": {"main.js": "main.3f2a.js"}}')
    assert_one_clean_line(run_main([*WALK, "--out", str(app)]), "that no run wrote")
    (app / "manifest.json").write_text('{"written_by": "biped-drake", "files": "main.js"}')
    assert_one_clean_line(run_main([*WALK, "--out", str(app)]), "that no run wrote")
    assert (app / "main.js").read_text() == "console.log(1)"


def test_an_earlier_run_that_resists_removal(run_folder, monkeypatch):
    """Its first removal fails as a read-only folder's would (the suite runs as root, for
    whom no chmod stops it): the run's folder is opened up and removed, and a part that
    still resists stays hidden beside the new run, which is no failed write."""
    real, calls = outputs.os.unlink, []

    def unlink_once_refused(path, *args, **kwargs):
        calls.append(path)
        if len(calls) == 1:
            raise PermissionError(13, "Permission denied", path)
        return real(path, *args, **kwargs)

    monkeypatch.setattr(outputs.os, "unlink", unlink_once_refused)
    assert run_main([*WALK, "--out", str(run_folder)]).returncode == 0
    assert not [p for p in run_folder.parent.iterdir() if p.name.startswith(".")] and len(calls) > 1
    def refused(path, *args, **kwargs):
        raise PermissionError(13, "Permission denied", path)

    monkeypatch.setattr(outputs.os, "unlink", refused)
    assert run_main([*WALK, "--out", str(run_folder)]).returncode == 0
    assert (run_folder / "log.npz").exists()  # the new run, though the old one stays hidden beside it


def test_a_folder_check_that_fails_at_the_swap_keeps_the_outputs(run_folder, monkeypatch):
    real, calls = outputs.first_foreign_file, []

    def unreadable_at_the_swap(folder):  # as a folder made unreadable while the run went on
        calls.append(folder)
        if len(calls) > 1:
            raise outputs.OutputError(f"cannot read {folder}/p")
        return real(folder)

    monkeypatch.setattr(outputs, "first_foreign_file", unreadable_at_the_swap)
    result = run_main([*WALK, "--out", str(run_folder)])
    assert_one_clean_line(result, "kept in")
    kept = Path(result.stderr.strip().split("kept in ")[1])
    assert (kept / "log.npz").is_file() and (kept / outputs.MANIFEST).is_file()


def test_a_commit_off_the_main_thread(tmp_path):
    """No signal handler can be set there: the swap goes on without one."""
    import threading

    done = {}

    def commit():
        with outputs.OutputFolder(tmp_path / "o") as folder:
            done["path"] = folder.commit(lambda staging: (staging / "a.txt").write_text("a"))

    thread = threading.Thread(target=commit)
    thread.start()
    thread.join()
    assert (done["path"] / "a.txt").read_text() == "a"


def test_an_interrupt_during_the_swap_says_the_outputs_are_complete(run_folder, monkeypatch):
    real = os.rename

    def rename_then_sigterm(src, dst):
        real(src, dst)
        os.kill(os.getpid(), signal.SIGTERM)  # held until both renames are done

    monkeypatch.setattr(outputs.os, "rename", rename_then_sigterm)
    result = run_main([*WALK, "--out", str(run_folder)])
    assert result.returncode == 130
    assert result.stderr.strip().splitlines() == [
        f"biped-drake: interrupted; the run had finished, its outputs are complete in {run_folder}"]
    assert (run_folder / "log.npz").exists() and not (run_folder / "replay.html").exists()  # the new run's
    assert not [p for p in run_folder.parent.iterdir() if p.name.startswith(".")]


def test_a_name_the_terminal_cannot_print_and_a_full_stdout(tmp_path):
    odd = os.fsdecode(bytes(tmp_path) + b"/x\xff")
    result = run_cli(*WALK[:-1], "--out", odd, env={**os.environ, "PYTHONIOENCODING": "utf-8"})
    assert result.returncode == 0 and "Traceback" not in result.stderr and "\\udcff" in result.stdout
    with open("/dev/full", "w") as full:
        done = subprocess.run([sys.executable, "-m", "biped_drake.cli", *WALK[:-1], "--out", str(tmp_path / "o")],
                              stdout=full, stderr=subprocess.PIPE, text=True)
    errors = [line for line in done.stderr.splitlines() if line.startswith("biped-drake:")]  # beside the progress bar
    assert done.returncode == 2 and errors == ["biped-drake: error: No space left on device"]
    assert "Traceback" not in done.stderr
    assert (tmp_path / "o" / "log.npz").exists()


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM])
def test_an_interrupt_while_pydrake_imports(sig, tmp_path):
    """The second the command line spends importing pydrake is no window for a traceback
    (an interrupt inside a compiled module's initialisation would be an ImportError)."""
    p = popen_hearing_ctrl_c([sys.executable, "-m", "biped_drake.cli", *WALK, "--out", str(tmp_path / "o")],
                             stderr=subprocess.PIPE, text=True)
    for _ in range(300):  # until pydrake's libraries are being loaded
        if "pydrake" in Path(f"/proc/{p.pid}/maps").read_text():
            break
        time.sleep(0.01)
    p.send_signal(sig)
    _, stderr = p.communicate(timeout=30)
    assert p.returncode == 130
    assert stderr.strip().splitlines() == ["biped-drake: interrupted; no output folder was changed"]
    assert not (tmp_path / "o").exists()
