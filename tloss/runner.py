"""The single-run interface: scenario -> machine -> trace -> summary.

API (stable; the sweep, timeline and check commands build on it):

- ``build_config(scenario=None, program=None, tloss=None, seed=None, **overrides) -> dict``:
  a validated, JSON-serialisable run configuration (raises ``tloss.errors.InputError``).
- ``run(config, trace=None) -> dict``: runs one descent and returns the summary dict
  (fields: program, scenario, tloss_percent, seed, sim_end_s, p66{servicer_passes, omissions,
  throttlings, lateness_s{max, mean}}, alarms[{code, t_s}], restarts, rodcomp_max_concurrency,
  touchdown (None or {t_s, vz_mps, vh_mps, tilt_deg}), cpu{busy, idle, stolen},
  throttle{max_step_pct}).  Pass an ``executive.trace.Trace(detail=True)`` to keep the full
  event trace.
- ``scenarios() -> list[(name, one_line)]``, ``programs() -> list[(name, one_line)]``.
"""
