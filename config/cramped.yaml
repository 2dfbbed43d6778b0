# The first arena of the replication (small, crowded, near-obstacle views in the majority),
# to show what the world does to every result. An overlay onto config/config.yaml:
#   snakemake -j2 --configfile config/cramped.yaml
# It combines with the other overlays (later files win): --configfile config/small.yaml config/cramped.yaml
scenario: data/scenarios/cramped.yaml
