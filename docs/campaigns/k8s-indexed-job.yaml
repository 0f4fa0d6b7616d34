# One mopl benchmark campaign as a Kubernetes Indexed Job: 8 shards of KUKA CABINET's 200
# runs, one core each, the reports written to a shared volume. The image holds the `mopl`
# binary (docs/campaigns/Dockerfile builds one); the claim `mopl-results` is any
# ReadWriteMany volume. Apply, wait, then merge:
#
#   kubectl apply -f docs/campaigns/k8s-indexed-job.yaml
#   kubectl wait --for=condition=complete --timeout=3h job/mopl-kuka-cabinet
#   kubectl apply -f docs/campaigns/k8s-merge-job.yaml
apiVersion: batch/v1
kind: Job
metadata:
  name: mopl-kuka-cabinet
spec:
  completionMode: Indexed
  completions: 8
  parallelism: 8
  backoffLimit: 4
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: bench
          image: mopl:latest
          resources:
            requests: {cpu: "1", memory: 1Gi}
            limits: {cpu: "1", memory: 2Gi}
          # Kubernetes numbers the pods of an Indexed Job 0-7 in JOB_COMPLETION_INDEX.
          command: ["sh", "-c"]
          args:
            - >-
              mopl bench kuka_cabinet --runs 200 --timeout 180 --threads 1
              --shard "$JOB_COMPLETION_INDEX/8"
              --json "/results/kuka_cabinet.shard$JOB_COMPLETION_INDEX.json"
          volumeMounts:
            - {name: results, mountPath: /results}
      volumes:
        - name: results
          persistentVolumeClaim: {claimName: mopl-results}
