name: csv_reference
duration_s: 2
robot: {backend: kinematic, model: ../../models/pioneer3dx.yaml}
reference: {type: csv, file: reference_ok.csv}
controller: {type: fl}
