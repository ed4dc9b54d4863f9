# The paper's uncertain condition (PAPER.md section 5). Every field takes the defaults of
# auvms_drake/scenario.py, where each value is cited or, where the paper leaves it open,
# justified. `auvms scenario show paper` prints them all.
name: paper
