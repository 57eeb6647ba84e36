"""The broken and good files the file-scoring tests share."""

import os
import sys

# pytest runs with --import-mode=importlib: put this folder on the path for the helpers
sys.path.insert(0, os.path.dirname(__file__))
