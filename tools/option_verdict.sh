# The verdict of a FourRooms option-discovery run that found the doorways
# (results/log.md, "Seed discipline"), as irvic-heatmap --expect flags;
# sourced by deploy/quickstart.sh and tools/run_option_seeds.sh.
option_verdict=(--expect 'options_reached>=8' --expect 'empowerment>=1.5' --expect 'doorway_ratio>=2'
                --expect 'doorway_percentile>=0.9' --expect 'doorway_auc_low>=0.8')
