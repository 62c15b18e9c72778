# Issue 14: the reflex controller of experiment A under descending commands (the thesis's
# future work): the command layer of graphs/overlays/commands.yaml, its speed loop closed on
# leg odometry (--set speed_feedback.rate=0: the feed-forward map alone). Change the commands
# from the command line, e.g.
#   --set speed.times=[0,30] --set speed.values=[0.08,0.14] --set gait.values=[1]
extends: reflex.yaml
overlays: [overlays/commands.yaml]
description: reflex controller with descending speed and gait commands (issue 14)
