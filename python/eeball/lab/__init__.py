"""The laboratory: tools made for one experiment (experiments/<date>-<subject>/), kept so that the
experiment can be rerun, apart from the product's commands. Entry points are named eeball-lab-*;
nothing in the product imports this package."""
