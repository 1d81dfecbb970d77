# rlns-run: one experiment cell = one algorithm on one problem over several seeds.
# Override anything on the command line, e.g.
#   rlns-run algorithm=pso problem=cec2015_f2 seeds=30 budget.population=1000 budget.iterations=500 runner.workers=2
# and sweep with Hydra's multirun:  rlns-run -m algorithm=ssa,pso,eo problem=cec2015_f1,cec2015_f2
# Each selection is merged over params/<group>/<choice>: every default of its _target_
# (rlns/catalogue.py), so the composed config lists every parameter.
defaults:
  - run_schema
  - params/algorithm@algorithm: ${algorithm}
  - algorithm: ssa_rlns
  - params/problem@problem: ${problem}
  - problem: cec2015_f4
  - runner: local
  - override hydra/job_logging: disabled
  - override hydra/hydra_logging: disabled
  - _self_

# The run's own settings (experiment_name, seeds, seed_start, budget.*, metrics.*,
# runner.*) take their defaults, checks and meanings from RunConfig, Budget, Metrics and
# Runner in rlns/config/validation.py; rlns-run --cfg job prints them composed.

hydra:
  output_subdir: null   # rlns writes its own provenance into every result row
  run:
    dir: .
  sweep:
    dir: ${runner.results_dir}/.sweeps/${experiment_name}  # beside the experiment folder, which holds run files only
    subdir: ${hydra.job.num}
  job:
    chdir: false
