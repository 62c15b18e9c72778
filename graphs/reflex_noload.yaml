# Experiment B: the network of the earlier work (Ferreira et al. 2014a), without the load
# pathway: mu_Load is removed and liftoff is excited by mu_PEP alone.
extends: reflex.yaml
description: reflex controller without load information, experiment B
nodes:
  mu_load: null
  pep_unloaded: null
edges:
  - {from: mu_pep.mu, to: liftoff.exc}
