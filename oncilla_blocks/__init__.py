"""The locomotion domain: the Oncilla-like MuJoCo plant, the thesis's neurons, gait analysis."""
