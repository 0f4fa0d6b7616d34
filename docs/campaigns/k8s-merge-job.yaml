# Joins the shards of k8s-indexed-job.yaml into the campaign's report on the same volume.
apiVersion: batch/v1
kind: Job
metadata:
  name: mopl-kuka-cabinet-merge
spec:
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: merge
          image: mopl:latest
          command: ["sh", "-c"]
          args:
            - mopl report merge /results/kuka_cabinet.shard*.json --out /results/kuka_cabinet.json
          volumeMounts:
            - {name: results, mountPath: /results}
      volumes:
        - name: results
          persistentVolumeClaim: {claimName: mopl-results}
