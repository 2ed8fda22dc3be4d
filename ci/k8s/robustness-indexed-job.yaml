# The robustness suite as a Kubernetes Indexed Job: each of the 4 completions is one shard.
# Kubernetes sets JOB_COMPLETION_INDEX (0..3); gaitgen reads it with GAITGEN_SHARD_COUNT, which
# must equal `completions` (the index is also read from the pod's annotation for the output name). Each pod writes /results/shard-<index>; merge afterwards with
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
          # No shell: Kubernetes expands $(SHARD_INDEX) from the env below in the argument vector.
          command: ["gaitgen"]
          args: ["robustness", "--suite", "/usr/local/share/gaitgen/suites/nightly.yaml",
                 "--out", "/results/shard-$(SHARD_INDEX)", "--jobs", "2", "--progress", "lines"]
          env:
            - name: SHARD_INDEX
              valueFrom:
                fieldRef:
                  fieldPath: metadata.annotations['batch.kubernetes.io/job-completion-index']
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
