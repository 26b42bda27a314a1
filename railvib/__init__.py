"""railvib: executable companion to a thesis on active vibration control of
flexible-bodied railway vehicles.

Modules, named for the domain idea they hold:

* :mod:`railvib.params`   vehicle, track and beam parameters (SI)
* :mod:`railvib.track`    track spectra, white-noise intensity, random tracks
* :mod:`railvib.beam`     free-free Euler-Bernoulli bending modes
* :mod:`railvib.model`    rigid and flexible side-view vehicle models
* :mod:`railvib.assess`   covariance, frequency-domain and time-domain RMS
* :mod:`railvib.thesis_data`  the published numbers to reproduce
* :mod:`railvib.scorecard`    reproduced vs published, with statuses
"""

__version__ = "0.1.0"
