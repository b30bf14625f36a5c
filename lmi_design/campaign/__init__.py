"""Design and validation campaigns: grids and Monte Carlo draws over a design's config, run on Dask.

A campaign (:class:`CampaignSpec`, read by :func:`load_campaign` from TOML) names a design, a base
config, grid axes and random draws, and what to run at each point. :func:`run_campaign` expands it
into pure tasks (:func:`run_point`, one :class:`CampaignPoint` in, one :class:`PointResult` out;
:func:`run_points` for a batch of them, the draws simulated together where the scenario can),
runs them on a local Dask cluster or an existing scheduler, and streams one row per point to
``results.csv``; ``--resume`` skips the points already there. :func:`summarise` and
:func:`plot_campaign` read the table back.
"""

from lmi_design.campaign.points import CampaignPoint, apply_override, expand_points
from lmi_design.campaign.progress import Progress, ProgressBar
from lmi_design.campaign.runner import CampaignRun, run_campaign
from lmi_design.campaign.spec import BoundCheck, CampaignSpec, GridAxis, RandomVary, load_campaign
from lmi_design.campaign.task import PointResult, run_point, run_points

__all__ = ["CampaignSpec", "GridAxis", "RandomVary", "BoundCheck", "load_campaign", "CampaignPoint",
           "expand_points", "apply_override", "PointResult", "run_point", "run_points", "CampaignRun", "run_campaign",
           "Progress", "ProgressBar"]
