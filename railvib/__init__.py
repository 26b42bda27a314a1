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
* :mod:`railvib.thesis_data`, ``published_ch5``, ``published_ch6``
  the published numbers to reproduce
* :mod:`railvib.scorecard`    reproduced vs published, with statuses
* :mod:`railvib.report`, :mod:`railvib.plots`  tables and figures for the book
"""

__version__ = "0.1.0"
