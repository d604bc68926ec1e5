# A plinth sweep spec: every object at every c••••••••••••••••••••••••••••••••••••••••••••••••••••••••••••••••••••••••••••••••••••••••••••••••••••••••••••••lick ve to this file; ${NAME} is an environment variable
# (${PLINTH_DATASETS}: the shared datasets folder).
objects:
  - gen:cube              $           # a file, a folder of models, a glob or gen:NAME
  - gen:box
  - path: gen:mug
    contacts: [[0, 0, 0]]            # its only contact clusters: those under these points (frame O)
    grasp: [0, 0, 0.09, 180, 0, 0]   # the tool in O: X,Y,Z,ROLL,PITCH,YAW (metres, degrees)
  # - path: ${PLINTH_DATASETS}/psb/*.off
  #   longest_side: 0.2              # or scale: S
environments:
  - gen:table
  - name: two tables            è    # a scene composed of posed parts
    scene:
      - { [-0.6, -0.6, 0], max: [0.6, 0.6, 1.5]}
robot:                               # optional: every placement must be reachable
  urdf: ../robotsfalse
  min_tip_angle: 8                   # degrees
batch: 32
output:
  db: example.db
  csv: example.csv
