# Host-side code: one library per job, and the command-line tools in cli/.
fmp_add_subdirectories()
