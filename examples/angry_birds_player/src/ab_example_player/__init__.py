"""An example third-party coop-sa operator: an Angry Birds player in its own package."""
