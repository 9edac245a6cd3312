"""The paper's reproduction."""
