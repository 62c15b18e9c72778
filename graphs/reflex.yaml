# Experiment A: the reflex controller of thesis section 5.1 (Figs. 5.3-5.5), one node per
# neuron type with the four legs as lanes. Parameters start from Table 7.1; a '# re-tuned'
# comment gives the reason wherever our plant needed another value.
extends: base.yaml
description: reflex controller (Ferreira 2014, section 5.1), experiment A
constants:
  b_angle: 1.0        # logistic slope per degree (not in the thesis)
  b_force: 4.0        # re-tuned from 1/N: with a 1 N threshold, 1/N leaves mu_GC at 0.27 in the air
nodes:
  # sensory interneurons, eqs 5.1-5.5 (Table 7.1 thresholds)
  mu_gc:   {type: interneuron.force, lanes: legs, params: {threshold: 1.0, slope: $b_force}}
  mu_load: {type: interneuron.force, lanes: legs, params: {threshold: 8.0, slope: $b_force}}
  mu_dc:   {type: interneuron.force, lanes: legs, params: {threshold: 10.0, slope: $b_force}}
  mu_aep:  {type: interneuron.angle, lanes: legs,
            params: {threshold: {fore: 8.0, hind: 10.0}, slope: $b_angle}}
  mu_pep:  {type: interneuron.angle, lanes: legs,
            params: {threshold: 5.0, slope: $b_angle, below: true}}
  pep_unloaded: {type: product, lanes: legs}       # mu_PEP AND NOT mu_Load (section 7.1.1)
  # motoneurons, eqs 5.9-5.11, started in their step phase
  stance:    {type: motoneuron, lanes: legs, params: {exc0: $in_stance}}
  swing:     {type: motoneuron, lanes: legs}
  touchdown: {type: motoneuron, lanes: legs}
  liftoff:   {type: motoneuron, lanes: legs, params: {exc0: $in_swing}}
  # direct actions, eqs 5.6-5.8
  stumbling: {type: reflex.stumbling, lanes: legs,
              # Table 7.1 hip targets; the knee target re-tuned to our knee angle convention
              # (flexion from straight, 65 at the stop): 100 lifts the foot ~4 cm
              params: {hip_target: {fore: -7.0, hind: -10.0}, knee_target: 100.0}}
  vestibular: {type: reflex.vestibulospinal, lanes: legs, params: {sign: {fore: 1, hind: -1}}}
  # joint outputs, eqs 5.12-5.13 (Table 7.1 rates)
  hip:  {type: joint.hip, lanes: legs, params: {alpha: 45, gamma: 400, theta0: $hip0}}
  # knee limits are ours (the thesis gives none): the repeller at kmax keeps the stumbling
  # flexion in range, the clip just above it holds it, since a command that gets past a
  # repeller is pushed further away (liftoff timing limits normal steps to ~85 deg)
  knee: {type: joint.knee, lanes: legs,
         params: {alpha: 300, gamma: 500, theta0: $knee0, kmin: 60, kmax: 105, hi: 107}}
edges:
  - {from: plant.foot_force, to: mu_gc.u}
  - {from: plant.foot_force, to: mu_load.u}
  - {from: plant.dorsum_force, to: mu_dc.u}
  - {from: plant.hip, to: mu_aep.u}
  - {from: plant.hip, to: mu_pep.u}
  - {from: mu_pep.mu, to: pep_unloaded.a}
  - {from: mu_load.not_mu, to: pep_unloaded.b}
  # single-limb network, Fig. 5.3
  - {from: mu_gc.mu, to: stance.exc}
  - {from: mu_gc.not_mu, to: swing.exc}
  - {from: mu_aep.mu, to: swing.inh}
  - {from: mu_aep.mu, to: touchdown.exc}
  - {from: pep_unloaded.y, to: liftoff.exc}
  # coordination, Figs. 5.4-5.5: a leg in the air inhibits its neighbours' liftoff
  - {from: mu_gc.not_mu, to: liftoff.inh, map: ipsilateral, name: inh_ipsi}
  - {from: mu_gc.not_mu, to: liftoff.inh, map: contralateral, name: inh_contra}
  # direct actions
  - {from: plant.hip, to: stumbling.hip}
  - {from: plant.knee, to: stumbling.knee}
  - {from: mu_dc.mu, to: stumbling.dorsum}
  - {from: mu_gc.not_mu, to: stumbling.swing}
  - {from: plant.knee, to: vestibular.knee}
  - {from: plant.pitch, to: vestibular.pitch}
  - {from: mu_gc.mu, to: vestibular.stance}
  # joint outputs and commands
  - {from: stance.psi, to: hip.stance}
  - {from: swing.psi, to: hip.swing}
  - {from: stumbling.hip_rate, to: hip.zeta}
  - {from: touchdown.psi, to: knee.touchdown}
  - {from: liftoff.psi, to: knee.liftoff}
  - {from: vestibular.knee_rate, to: knee.zeta}
  - {from: stumbling.knee_rate, to: knee.zeta}
  - {from: hip.cmd, to: plant.hip_cmd}
  - {from: knee.cmd, to: plant.knee_cmd}
