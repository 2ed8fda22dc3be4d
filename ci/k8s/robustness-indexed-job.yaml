# The robustness suite as a Kubernetes Indexed Job: each of the 4 completions is one shard.
# Kubernetes sets JOB_COMPLETION_INDEX (0..3); gaitgen reads it with GAITGEN_SHARD_COUNT, which
# must equal `completions`. Each pod writes /results/shard-<index>; merge afterwards with
#   gaitgen robustness merge /results/shard-* --out /results/merged
# The image is one with the gaitgen binary installed (e.g. built from this repository with
# ci/install-deps.sh); the volume must be shared by all pods (ReadWriteMany).
apiVersion: batch/v1
kind: Job
metadata:
  name: gaitgen-robustness-nightly
spec:
  completionMode: Indexed
  completions: 4
  parallelism: 4
  backoffLimit: 2
  activeDeadlineSeconds: 7200
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: robustness
          image: gaitgen:latest
          command: ["/bin/sh", "-c"]
          args:
            - >-
              gaitgen robustness --suite /usr/local/share/gaitgen/suites/nightly.yaml
              --out /results/shard-${JOB_COMPLETION_INDEX} --jobs 2 --quiet
          env:
            - name: GAITGEN_SHARD_COUNT
              value: "4"
          resources:
            requests: {cpu: "2", memory: 1Gi}
            limits: {cpu: "2", memory: 2Gi}
          volumeMounts:
            - {name: results, mountPath: /results}
      volumes:
        - name: results
          persistentVolumeClaim:
            claimName: gaitgen-robustness-results
