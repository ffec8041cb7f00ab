# How the quick start judges an option-discovery run (results/log.md, "Seed
# discipline"), sourced by deploy/quickstart.sh and read by the option-seeds study (tools/experiments/option_seeds.py):
# the parameters it maps (the run's final ones, from round 3 on: "Tuning
# round 3"), and on FourRooms the verdict of a run that found the doorways, as
# irvic-heatmap --expect flags.
option_map=(--parameters final)
option_verdict=(--expect 'options_reached>=8' --expect 'empowerment>=1.5' --expect 'doorway_ratio>=2'
                --expect 'doorway_percentile>=0.9' --expect 'doorway_auc_low>=0.8')
