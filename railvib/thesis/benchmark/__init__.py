"""``python -m railvib benchmark``: your controller, your vehicle, beside the thesis's.

The benchmark puts every design of the thesis's registry
(:mod:`railvib.thesis.designs`) and the user's controllers through one set
of studies (:mod:`railvib.studies.benchmark`) on the thesis's vehicle or the
user's, and reports them in a table, as JSON or as an HTML page.

Specification
-------------
* **Vehicle**: :class:`railvib.params.VehicleParams`, the thesis's by
  default; a TOML file sets any of its fields (SI units,
  :func:`~railvib.thesis.benchmark.inputs.read_vehicle`). The study is the
  thesis's (:func:`~railvib.thesis.benchmark.command.setup_for`): piezo
  configuration 3 placed from the body's own mode shapes, two bending modes,
  ideal actuators, the limits of :class:`railvib.setup.Limits`; the
  thesis's designs are made anew for the vehicle.
* **Track**: the random track of the thesis at the vehicle's speed and
  roughness (``speed``, ``track_roughness``), the rear wheelset seeing the
  front one's input delayed by ``bogie_spacing / speed``.
* **Controller**: a Python file defining ``controller(setup)``
  (:func:`~railvib.thesis.benchmark.inputs.load_controller`), reading plant
  outputs ``acc_L, acc_C, acc_R`` (m/s^2), ``defl_L, defl_R`` (m), ``s_1..``
  (V) and driving ``u_L, u_R`` (N), ``V_1..`` (V).
* **Measures**: those of :mod:`railvib.studies.benchmark`; the Monte Carlo
  closes the suspension forces behind the lag of
  :func:`~railvib.thesis.benchmark.command.robustness_setup` and draws the
  vehicles within :func:`~railvib.thesis.benchmark.command.ranges_for`.
  Designs are ranked by the EN 12299 mean comfort at the body's centre.

Modules: :mod:`~railvib.thesis.benchmark.inputs` (the two files),
:mod:`~railvib.thesis.benchmark.command` (the run, JSON, tables, command
line), :mod:`~railvib.thesis.benchmark.report` (the HTML page and its
figures).
"""

from .command import (DEFAULT_DRAWS, Benchmark, Inputs, document, main, prepare, ranges_for,
                      robustness_setup, run, setup_for, tables)
from .inputs import VEHICLE_FIELDS, BenchmarkInputError, load_controller, read_vehicle

__all__ = ["DEFAULT_DRAWS", "Benchmark", "Inputs", "document", "main", "prepare", "ranges_for",
           "robustness_setup", "run", "setup_for", "tables", "VEHICLE_FIELDS",
           "BenchmarkInputError", "load_controller", "read_vehicle"]
