"""Design files: TOML in, validated frozen SI records out."""
from .errors import DesignError
from .loader import Design, load_design
from .sections import SECTIONS

__all__ = ["Design", "DesignError", "load_design", "SECTIONS"]
