"""EANT2 (Siebel & Sommer 2007): structural exploration by mutation (mutation), weights by CMA-ES\nand diversity-keeping selection (selection), driven as one ask/tell method (algorithm)."""
