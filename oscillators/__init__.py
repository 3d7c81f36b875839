"""oscillators package."""
