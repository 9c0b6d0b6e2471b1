//! Fuzzy inference: terms, variables, rules, Mamdani and Sugeno systems, MATLAB .fis files.
