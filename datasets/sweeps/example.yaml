# A plinth sweep spec: every object at every click of every environment (plinth sweep SPEC).
# Relative paths are relative to this file; ${NAME} is an environment variable
# (${PLINTH_DATASETS}: the shared datasets folder).
objects:
  - gen:cube                         # a file, a folder of models, a glob or gen:NAME
  - gen:box
  - path: gen:mug
    contacts: [[0, 0, 0]]            # its only contact clusters: those under these points (frame O)
    grasp: [0, 0, 0.09, 180, 0, 0]   # the tool in O: X,Y,Z,ROLL,PITCH,YAW (metres, degrees)
  # - path: ${PLINTH_DATASETS}/psb/*.off
  #   longest_side: 0.2              # or scale: S
environments:
  - gen:table
  - name: two tables                 # a scene composed of posed parts
    scene:
      - {path: gen:table, pose: [0, 0, 0]}
      - {path: gen:table, pose: [1.4, 0, 0, 90]}   # X,Y,Z[,YAW] or X,Y,Z,ROLL,PITCH,YAW
clicks:                              # or grid:0.1, random:N[:SEED] or X,Y,Z;X,Y,Z
  grid: 0.15
  region: {min: [-0.6, -0.6, 0], max: [0.6, 0.6, 1.5]}
robot:                               # optional: every placement must be reachable
  urdf: ../robots/ur5.urdf
  base: [0, -0.7, 0.75, 90]          # X,Y,Z[,YAW] in the environment
  preplace_lift: 0.1
placement:
  yaw_steps: 4
  clearance: false
  min_tip_angle: 8                   # degrees
batch: 32
output:
  db: example.db
  csv: example.csv
