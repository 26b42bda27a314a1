"""railvib: executable companion to a thesis on active vibration control of
flexible-bodied railway vehicles.

Modules, named for the domain idea they hold:

* :mod:`railvib.params`   vehicle, track and beam parameters (SI)
* :mod:`railvib.track`    track spectra, white-noise intensity, random tracks
* :mod:`railvib.beam`     free-free Euler-Bernoulli bending modes
* :mod:`railvib.model`    rigid and flexible side-view vehicle models
* :mod:`railvib.assess`   covariance, frequency-domain and time-domain RMS
* :mod:`railvib.hydraulic`  electro-hydraulic actuator and its force loop
* :mod:`railvib.piezo`    piezo stack actuator and patch sensor constants
* :mod:`railvib.placement`  norms and indices for placing piezo elements
* :mod:`railvib.skyhook`  modal skyhook suspension controller
* :mod:`railvib.lqg`      LQG suspension controller
* :mod:`railvib.closed_loop`  vehicle + controller (+ actuators) loops
* :mod:`railvib.structural_damping`  piezo damping controller K_1 (chapter 7)
* :mod:`railvib.decentralized`  K_1 with a suspension controller (chapter 7)
* :mod:`railvib.centralized`  H2 and H-infinity designs (chapter 8)
* :mod:`railvib.mpc`      MPC from a mixed H2/H-infinity LMI (chapter 8)
* :mod:`railvib.thesis_data`, ``published_ch5`` ... ``published_ch9``
  the published numbers to reproduce
* :mod:`railvib.scorecard`    reproduced vs published, with statuses
* :mod:`railvib.report`, :mod:`railvib.plots`  tables and figures for the book
* :mod:`railvib.signals`  looking up named signals
"""

__version__ = "0.1.0"
