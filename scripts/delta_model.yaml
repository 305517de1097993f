# rope_paper --config scripts/delta_model.yaml: the delta experiment at the paper's counts (41
# deltas, 20 seeds), Figs. 6-7 at one seed each: what worlds/delta_model.json is fitted on.
fig6_seeds: 1
fig6_budgets_s: [0.0, 0.5]
fig7_seeds: 1
fig7_iterations: [25]
