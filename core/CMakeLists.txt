# core/: what every folder shares and nothing else: errors, atomic files,
# number formatting, text tables, SVG plots and the progress interface.
# Depends on no other folder and on no library beyond the standard one.
bodytwin_library(bodytwin_core)
