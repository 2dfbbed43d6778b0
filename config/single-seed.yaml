# One seed at paper scale, as the paper's single run:
#   snakemake -j2 --configfile config/single-seed.yaml
seeds: [0]
