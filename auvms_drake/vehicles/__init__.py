"""The shipped vehicles: their models (models/, installed as auvms_drake/models) and every
number cited to its source (`bluerov2_heavy`: the BlueROV2 Heavy with a 4-DOF arm;
`paper_auvms`: the planar AUVMS of Londhe et al. 2017). Their scenarios are
auvms_drake/scenarios/*.yaml.
"""
