"""The task functions the pool tests send to workers live in a module workers can import."""

import os
import sys

# pytest runs with --import-mode=importlib: put this folder on the path for the helpers
sys.path.insert(0, os.path.dirname(__file__))
