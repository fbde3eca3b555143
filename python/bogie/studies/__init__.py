"""The paper's studies, each a function ``study(params, settings, out, ...)`` returning a result
(:mod:`bogie._internal.result`) and a settings dataclass with the presets ``paper``, ``quick`` and
``smoke`` (:mod:`bogie.studies.settings`):

- :mod:`bogie.studies.linear_report`: critical speeds, modes and root loci of four cases;
- :mod:`bogie.studies.design_maps`: Figs. 2 and 4; :mod:`bogie.studies.pareto_fronts`: Fig. 3;
- :mod:`bogie.studies.delay_figures`: Figs. 5-8 (their sweeps in :mod:`bogie.studies.delay_sweeps`);
- :mod:`bogie.studies.root_loci`: Fig. 9; :mod:`bogie.studies.critical_speeds`;
  :mod:`bogie.studies.cta_accuracy`;
- :mod:`bogie.studies.nonlinear_figures`: Figs. 10 and 11 and the ramp test (results in
  :mod:`bogie.studies.time_histories`, :mod:`bogie.studies.bifurcation_results`).

"""
