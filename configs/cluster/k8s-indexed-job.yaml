# A sharded Footfall run on Kubernetes (docs/cluster.md): an Indexed Job of N pods, pod I
# converting shard I/N (JOB_COMPLETION_INDEX, which Kubernetes sets in each pod, is I), then
# a Job that merges the shards into one tree. Both run configs/cluster/footfall-task.sh, the
# command lines the Slurm script (slurm-array.sh) runs too.
#
# Kubernetes has no dependency between Jobs: apply the shards, wait for them, then the merge:
#
#   kubectl apply -f configs/cluster/k8s-indexed-job.yaml -l footfall/stage=shards
#   kubectl wait --for=condition=complete --timeout=24h job/footfall-shards
#   kubectl apply -f configs/cluster/k8s-indexed-job.yaml -l footfall/stage=merge
#   kubectl wait --for=condition=complete --timeout=1h job/footfall-merge
#
# To change N, change it in three places: the shard Job's completions (and parallelism, the
# pods at once) and the "4" of both commands. The image holds a built clone of Footfall at
# /opt/footfall (docs/cluster.md shows one way to build it); the volume "footfall-data" (a
# ReadWriteMany PersistentVolumeClaim: every pod writes its shard there and the merge reads
# them all) holds the config, the corpus and the outputs: /data/footfall.yaml,
# /data/out.shards/I and /data/out.
apiVersion: batch/v1
kind: Job
metadata:
  name: footfall-shards
  labels:
    footfall/stage: shards
spec:
  completionMode: Indexed
  completions: 4
  parallelism: 4
  backoffLimit: 4
  template:
    metadata:
      labels:
        footfall/stage: shards
    spec:
      restartPolicy: Never
      containers:
        - name: shard
          image: footfall:latest
          imagePullPolicy: IfNotPresent
          command: ["/bin/sh", "/opt/footfall/configs/cluster/footfall-task.sh",
                    "shard", "/data/footfall.yaml", "/data/out", "4"]
          env:
            - name: FOOTFALL
              value: /opt/footfall/build/release/tools/footfall
          resources:
            requests:
              cpu: "2"
              memory: 2Gi
          volumeMounts:
            - name: data
              mountPath: /data
      volumes:
        - name: data
          persistentVolumeClaim:
            claimName: footfall-data
---
apiVersion: batch/v1
kind: Job
metadata:
  name: footfall-merge
  labels:
    footfall/stage: merge
spec:
  completions: 1
  parallelism: 1
  backoffLimit: 0
  template:
    metadata:
      labels:
        footfall/stage: merge
    spec:
      restartPolicy: Never
      containers:
        - name: merge
          image: footfall:latest
          imagePullPolicy: IfNotPresent
          command: ["/bin/sh", "/opt/footfall/configs/cluster/footfall-task.sh",
                    "merge", "/data/out", "4"]
          env:
            - name: FOOTFALL
              value: /opt/footfall/build/release/tools/footfall
          resources:
            requests:
              cpu: "1"
              memory: 1Gi
          volumeMounts:
            - name: data
              mountPath: /data
      volumes:
        - name: data
          persistentVolumeClaim:
            claimName: footfall-data
