"""State estimation: MSS's estimators under MSS's names, and the vessel model's own EKF."""
